# The default scenario: the paper made well-posed for a 1 kHz digital controller.
# Exactly three changes from paper.yaml, each marked CHANGE and argued in docs/scenarios.md:
#   1. a drive inertia of 0.05 kg·m² on joint 4, in the plant and in DSC's nominal model;
#   2. the leakage of eq. 36 at k = 0.1 instead of 15;
#   3. the adaptation gain m = 3·10⁴ instead of 200.
name: default
description: the paper made well-posed for a 1 kHz digital controller (three changes, docs/scenarios.md)
control_period_s: 0.001        # "The control period of the system is chosen as 1ms"
duration_s: 10.0               # the figures and tables cover 10 s
initial_state:                 # "The initial state of the system is zero"
  position: [0.0, 0.0, 0.0, 0.0]
  velocity: [0.0, 0.0, 0.0, 0.0]
model:
  link_mass: [10.0, 5.0, 3.0, 3.0]   # m1, m2, m3, m4 [kg]
  link1_length: 0.200                # l1 [m]
  link2_length: 0.250                # l2 [m]
  tool_radius: 0.030                 # r = 30 mm, the R of I4zz = m4 R²/2
  base_height: 0.0                   # d1, not given; only shifts the tool's z
  gravity: 9.81
  drive_inertia: [0.0, 0.0, 0.0, 0.05]   # CHANGE 1: joint 4 drive inertia [kg m²], plant and DSC model
plant:
  substeps: 10                       # inner steps per 1 ms period (docs/plant.md)
  torque_limit: [.inf, .inf, .inf, .inf]
  stroke_limits: [-.inf, .inf]
  divergence_velocity: 1000.0        # |q̇| above this counts as diverged and stops the run
  link_mass_scale: [1.0, 1.0, 1.0, 1.0]   # the arm's link masses / model.link_mass (DSC and CTC keep the model's)
  friction:
    enabled: true
    coulomb: [3.1, 2.7, 0.75, 16.0]            # f_c
    static: [19.0, 19.0, 9.5, 100.0]           # f_s
    viscous: [0.9, 0.9, 0.6, 6.0]              # f_v
    stribeck_velocity: [0.39, 0.39, 0.15, 0.39]  # s
  uncertainty:                       # ΔM = 0.2 sin(2t) M, ΔC = 0.1 sin(2t) C, ΔG = 0.05 sin(2t) G
    enabled: true
    inertia_fraction: 0.2
    coriolis_fraction: 0.1
    gravity_fraction: 0.05
    angular_frequency: 2.0
controllers:
  dsc:
    c1: 1.0        # "for the convenience of calculation, let c1 = 1"
    c2: 50.0
    u: 0.01        # filter coefficient
  fadsc:
    c1: 1.0
    c2: 50.0
    u: 0.01
    m: 30000.0     # CHANGE 3: adaptation gain (paper: 200)
    k: 0.1         # CHANGE 2: leakage of eq. 36 (paper: 15)
    inputs: [q1, q2, q3, q4]     # 3^4 = 81 rules per joint
    sets:
      centres: [-1.25, 0.0, 1.25]
      width: 0.6
  ctc:            # computed-torque baseline (not in the paper): K_p = w^2, K_d = 2 w, w = 200 rad/s (docs/controllers.md)
    kp: [40000.0, 40000.0, 40000.0, 40000.0]
    kd: [400.0, 400.0, 400.0, 400.0]
trajectories:
  mixed_sine:                        # q_d = 0.2 sin 5t + 0.2 sin 3t + 0.2 sin t on every joint
    amplitudes: [0.2, 0.2, 0.2]
    angular_frequencies: [5.0, 3.0, 1.0]
  triangle:                          # slope k = 0.4 (joints 1, 2, 4) and 0.16 (joint 3)
    slopes: [0.4, 0.4, 0.16, 0.4]
    period_s: 5.0                    # zero crossings every 2.5 s (docs/trajectories.md)
loop:                                # the loop's decisions, the same in every mode (docs/loop-decisions.md)
  command_loss:                      # a period with no accepted command: hold, ramp to zero, latch a stop
    hold_periods: 20                 # H: ride through a gap as long as the host's own worst stalls (~20 ms)
    ramp_periods: 50                 # R: then ramp the torque to zero over 50 ms, then stop (latched)
  failover_after_periods: 5          # a standby that served this many periods in a row takes over
  standby_eligible_after: 200        # a standby serves or takes over only after this many answers (settled filters)
  command_torque_bound: 1.0e4        # any |torque| above this is rejected (out_of_range), not saturated
  swap:
    blend_periods: 500               # B: a swap moves from the old law's torque to the new one's over B periods (docs/deployment.md "Bumpless swap")
