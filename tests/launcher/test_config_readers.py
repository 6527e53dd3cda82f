"""The launcher's YAML readers (deploy/placement, deploy/scara_deploy/dds_config.py) parse YAML with
PyYAML: any layout yaml-cpp accepts is accepted; the keys and values stay strict, and a refusal
names file, line, key and rule."""
import os
import unittest

import launcher_env
from scara_deploy import dds_config
from scara_deploy import placement

ROLES = ("plant", "controller", "standby", "trajgen", "monitor")


def write(test, name, text):
    path = os.path.join(launcher_env.scratch(test), name)
    with open(path, "w") as handle:
        handle.write(text)
    return path


BLOCK_STYLE = """\
# block style, comments, quoted keys: valid YAML the regular expressions refused
"realtime":
  plant:
    cpus:
      - 1
    fifo_priority: 50     # FIFO
    wake_early_us: 100
    keep_awake: false
  controller: {cpus: [1], fifo_priority: 50}
  standby:    {cpus: [0], fifo_priority: 40}
  trajgen:    {fifo_priority: 20, cpus: [0]}
  monitor:
    {cpus: [0], fifo_priority: 10}
lockstep: {plant: {cpus: [1], fifo_priority: 0}, controller: {cpus: [1], fifo_priority: 0},
           standby: {cpus: [0], fifo_priority: 0}, trajgen: {cpus: [0], fifo_priority: 0},
           monitor: {cpus: [0], fifo_priority: 0}}
"""


class Placement(unittest.TestCase):
    def test_the_repositorys_file(self):
        table = placement.load(os.path.join(launcher_env.REPO, "deploy", "placement.yaml"))
        self.assertEqual(set(table), {"realtime", "lockstep"})
        for clock in table:
            for role in ROLES:
                cpus, priority = table[clock][role]
                self.assertTrue(cpus and all(isinstance(c, int) for c in cpus))
                self.assertTrue(0 <= priority <= 99)

    def test_any_yaml_layout_gives_the_same_table(self):
        table = placement.load(write(self, "p.yaml", BLOCK_STYLE))
        self.assertEqual(table["realtime"]["plant"], ((1,), 50))
        self.assertEqual(table["realtime"]["trajgen"], ((0,), 20))
        self.assertEqual(table["realtime"]["plant_wake_early_us"], 100)
        self.assertIs(table["realtime"]["plant_keep_awake"], False)
        self.assertEqual(table["lockstep"]["monitor"], ((0,), 0))
        self.assertEqual(table["lockstep"]["plant_wake_early_us"], 0)

    def refused(self, text, *parts):
        path = write(self, "bad.yaml", text)
        with self.assertRaises(placement.PlacementError) as caught:
            placement.load(path)
        message = str(caught.exception)
        self.assertTrue(message.startswith(path), message)
        for part in parts:
            self.assertIn(part, message)
        return message

    def test_bad_files_are_refused_naming_line_key_and_rule(self):
        good = "  controller: {cpus: [1], fifo_priority: 0}\n  standby: {cpus: [0], fifo_priority: 0}\n" \
               "  trajgen: {cpus: [0], fifo_priority: 0}\n  monitor: {cpus: [0], fifo_priority: 0}\n"
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: 100}\n" + good,
                     ":2: lockstep.plant.fifo_priority: must be in 0..99, got 100")
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: true}\n" + good,
                     "lockstep.plant.fifo_priority: must be an integer, got True")
        self.refused("lockstep:\n  plant: {cpus: [x], fifo_priority: 0}\n" + good,
                     "lockstep.plant.cpus: 'x' is not a CPU number")
        self.refused("lockstep:\n  plant: {cpus: [], fifo_priority: 0}\n" + good, "must name at least one CPU")
        self.refused("lockstep:\n  plant: {cpus: [1]}\n" + good, "lockstep.plant.fifo_priority: missing")
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: 0, nice: 3}\n" + good,
                     "lockstep.plant.nice: unknown key")
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: 0}\n  plant: {cpus: [1], fifo_priority: 0}\n",
                     ":3: 'plant' appears twice")
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: 0}\n", "lockstep: no placement for controller")
        self.refused("sometimes:\n  plant: {cpus: [1], fifo_priority: 0}\n",
                     ":1: 'sometimes': must be one of lockstep, realtime")
        self.refused("lockstep:\n  robot: {cpus: [1], fifo_priority: 0}\n", ":2: lockstep.robot: unknown role")
        self.refused("lockstep:\n  controller: {cpus: [1], fifo_priority: 0, wake_early_us: 5}\n",
                     "only the plant has a release to wake for")
        self.refused("lockstep:\n  plant: {cpus: [1], fifo_priority: 0, keep_awake: maybe}\n" + good,
                     "keep_awake: must be true or false, got 'maybe'")
        self.refused("lockstep:\n  plant: {cpus: [1\n", "not valid YAML")
        self.refused("- 1\n- 2\n", "must be a mapping of clocks")

    def test_an_empty_file_places_nothing(self):
        self.assertEqual(placement.load(write(self, "empty.yaml", "# nothing\n")), {})

    def test_a_missing_file(self):
        with self.assertRaisesRegex(placement.PlacementError, "cannot be read"):
            placement.load("/nonexistent/placement.yaml")


class DdsConfig(unittest.TestCase):
    def test_the_repositorys_topics_yaml(self):
        config = dds_config.load(os.path.join(launcher_env.REPO, "deploy", "dds", "topics.yaml"))
        self.assertTrue(0 <= config["domain_id"] <= 232)
        self.assertTrue(config["accepted_controller_ids"])

    def test_a_block_style_list_and_quoted_values(self):
        path = write(self, "topics.yaml", "loop:\n  accepted_controller_ids:\n    - 3\n    - 1\n"
                                          "  reference_lookahead: 32\n'domain_id': 17   # quoted key\n")
        self.assertEqual(dds_config.load(path), {"domain_id": 17, "accepted_controller_ids": [3, 1]})

    def test_refusals_name_file_line_and_key(self):
        cases = (("domain_id: 300\nloop: {accepted_controller_ids: [1]}\n", ":1: 'domain_id': must be in 0..232"),
                 ("loop: {accepted_controller_ids: [1]}\n", "'domain_id': missing"),
                 ("domain_id: 1\nloop: 3\n", ":2: 'loop': must be a mapping"),
                 ("domain_id: 1\nloop: {accepted_controller_ids: []}\n", "must be a non-empty list of integers"),
                 ("domain_id: 1\nloop: {accepted_controller_ids: [1, 0]}\n",
                  "'loop.accepted_controller_ids[1]': must be an integer in 1..2147483647, got 0"),
                 ("domain_id: 1\nloop: {accepted_controller_ids: [1, 1]}\n", "duplicate id 1"),
                 ("domain_id: 1\nloop: {}\n", "'loop.accepted_controller_ids': missing"),
                 ("domain_id: 1\ndomain_id: 2\n", ":2: 'domain_id' appears twice"))
        for text, part in cases:
            path = write(self, "topics.yaml", text)
            with self.assertRaises(dds_config.DdsConfigError, msg=text) as caught:
                dds_config.load(path)
            self.assertIn(part, str(caught.exception))
            self.assertTrue(str(caught.exception).startswith(path))


if __name__ == "__main__":
    unittest.main()
