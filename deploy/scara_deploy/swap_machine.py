"""The launcher's hot-swap state machine (docs/deployment.md "Hot swap on request"), pure: requests
and the plant's live status in, actions out. It starts, signals and stops nothing itself; the
supervisor carries out the actions, so tests/launcher drives every transition without a process.

Requests come from deploy/swap as files DIR/swap-requests/*.request.json:
  {"to": KIND [, "settle": N]}   start a new KIND controller as a standby; once the plant made it
                                 active and the blend is over, stop the old active's process
  {"to_id": N}                   make the running controller N active (SIGUSR1: it asks the plant
                                 for promotion); the old active stays a standby
A malformed request is refused with a reply naming the file and the rule; the run goes on.

Controllers are seen as ControllerView(name, id, kind, exit_code), exit_code None while running;
`name` is the process's unique name in the run (its log is DIR/<name>.log).
"""
import json
import signal
from dataclasses import dataclass


@dataclass(frozen=True)
class ControllerView:
    name: str
    id: int
    kind: str
    exit_code: int = None

    @property
    def running(self):
        return self.exit_code is None


# Actions, carried out by the supervisor in the order given.
@dataclass(frozen=True)
class Say:
    text: str
    error: bool = False


@dataclass(frozen=True)
class StartController:
    name: str
    kind: str
    controller_id: int
    settle: int


@dataclass(frozen=True)
class SignalPromotion:
    name: str  # SIGUSR1 to this controller: it asks the plant to make it active


@dataclass(frozen=True)
class StopController:
    name: str


@dataclass(frozen=True)
class Reply:
    path: str  # the request's .done.json (deploy/swap waits for it); None: nobody waits
    summary: dict


@dataclass(frozen=True)
class WritePids:
    pass


REQUEST_KEYS = ("to", "to_id", "settle")


def parse_request(path, text, kinds, default_settle):
    """(request, None) or (None, why) for the text of a request file; `why` names the file and the
    rule. A request is {"to": KIND[, "settle": N >= 1]} or {"to_id": N}."""
    if text is None:
        return None, f"{path}: cannot be read"
    try:
        data = json.loads(text)
    except ValueError as error:
        return None, f"{path}: not valid JSON ({error})"
    if not isinstance(data, dict):
        return None, (f"{path}: must be a JSON object {{\"to\": KIND}} or {{\"to_id\": N}}, "
                      f"got {type(data).__name__ if data is not None else 'null'}")
    unknown = [key for key in data if key not in REQUEST_KEYS]
    if unknown:
        return None, f"{path}: '{unknown[0]}': unknown key; a request has {', '.join(REQUEST_KEYS)}"
    if ("to" in data) == ("to_id" in data):
        return None, f"{path}: must have exactly one of 'to' (a kind) and 'to_id' (a running controller's id)"
    if "to" in data:
        if data["to"] not in kinds:
            return None, f"{path}: 'to': must be one of {', '.join(kinds)}, got {data['to']!r}"
        settle = data.get("settle", default_settle)
        if type(settle) is not int or settle < 1:
            return None, f"{path}: 'settle': must be an integer >= 1, got {settle!r}"
        return {"to": data["to"], "source": "deploy/swap", "settle": settle}, None
    if "settle" in data:
        return None, f"{path}: 'settle': only with 'to' (a new controller settles; a running one has)"
    if type(data["to_id"]) is not int:
        return None, f"{path}: 'to_id': must be an integer id, got {data['to_id']!r}"
    return {"switch_to": data["to_id"], "source": "deploy/swap --to-id"}, None


def describe_exit(code):
    return f"killed by signal {-code} ({signal.Signals(-code).name})" if code < 0 else f"exit status {code}"


def _summary(swap):
    """A swap as the report and deploy/swap see it (the machine's own bookkeeping left out)."""
    return {k: v for k, v in swap.items() if not k.startswith("_")}


class SwapMachine:
    def __init__(self, kinds, ids, default_settle, timeout_s):
        self.kinds, self.ids, self.default_settle, self.timeout_s = list(kinds), list(ids), default_settle, timeout_s
        self.queue = []     # accepted requests, in arrival order
        self.current = None  # the swap in progress
        self.done = []      # summaries of every finished swap (report.json "launcher_swaps")

    # --- requests -----------------------------------------------------------------------------
    def receive(self, path, text, reply_path):
        """A request file's text; queues it, or refuses it (a reply and a message) and goes on."""
        request, why = parse_request(path, text, self.kinds, self.default_settle)
        if request is None:
            return [Reply(reply_path, {"result": f"failed: {why}"}),
                    Say(f"deploy/launch: swap request refused: {why}", error=True)]
        request["_reply"] = reply_path
        self.queue.append(request)
        return []

    # --- one supervision step -------------------------------------------------------------------
    def step(self, now, live, controllers):
        """`now`: monotonic seconds; `live`: the plant's live_plant.json ({} before it exists);
        `controllers`: ControllerView of every controller started so far, in start order."""
        actions = []
        if self.current is None and self.queue and live:
            self.current = self.queue.pop(0)
            actions += self._begin(now, live, controllers)
        if self.current is not None and "result" not in self.current:
            actions += self._follow(now, live, controllers)
        if self.current is not None and "result" in self.current:
            actions += self._close()
        return actions

    def finish(self):
        """The run ended: a swap still in progress is not completed."""
        if self.current is None:
            return []
        self.current.setdefault("result", "not completed: the run ended first")
        return self._close(say=False)

    # --- transitions ----------------------------------------------------------------------------
    def _begin(self, now, live, controllers):
        swap = self.current
        old_id = live.get("active_controller")
        common = dict(from_id=old_id, from_kind=kind_of(controllers, old_id), started_sim=live.get("sim_time_s", 0.0),
                      started_period=live.get("periods", 0), _started_wall=now)
        sim = common["started_sim"]
        if "switch_to" in swap:
            # deploy/swap --to-id: onto a controller that already runs; SIGUSR1 makes it ask the
            # plant for promotion (docs/deployment.md). Nothing is started or stopped.
            target = next((c for c in controllers if c.id == swap["switch_to"] and c.running), None)
            if target is None:
                swap["result"] = f"failed: no running controller has id {swap['switch_to']}"
                return []
            if target.id == old_id:
                swap["result"] = f"failed: id {target.id} is already the active controller"
                return []
            swap.update(common, to_id=target.id, to=target.kind, keep_old=True, _process=target.name)
            return [SignalPromotion(target.name),
                    Say(f"deploy/launch: switch at sim {sim:.3f} s: asked controller id {target.id} ({target.kind}) "
                        f"to take over from id {old_id}")]
        new_id = free_id(self.ids, controllers)
        if new_id is None:
            swap["result"] = "failed: no free controller id"
            return []
        name = f"controller-{new_id}-{len(controllers)}"
        swap.update(common, to_id=new_id, _process=name)
        return [StartController(name, swap["to"], new_id, swap["settle"]),
                Say(f"deploy/launch: swap at sim {sim:.3f} s: controller id {new_id} ({swap['to']}) joins as standby, "
                    f"settles for {swap['settle']} periods, then takes over from id {old_id}")]

    def _follow(self, now, live, controllers):
        swap = self.current
        # Normally a swap event; a failover if the old active fell silent first. The old process
        # is stopped once the plant has recorded the event and the blend from its answers to the
        # new one's (loop.swap.blend_periods) is over.
        # The event is looked up whatever the active is now: the plant may have failed over away
        # from the new active before this step saw it active (a host stall of F periods right after
        # the switch; live_plant.json is sampled, not a stream). The swap happened all the same.
        events = live.get("events", [])
        event = next((e for e in reversed(events)
                      if e.get("to") == swap["to_id"] and e.get("period", -1) >= swap["started_period"]), None)
        keep_old = swap.get("keep_old", False)
        lost = None if event is None else next(
            (e for e in events if e.get("from") == swap["to_id"] and e.get("period", -1) > event["period"]), None)
        if lost is not None:
            # Done, then lost again: the controller that took over keeps running whatever the swap
            # asked (the old one may be the active again), and the report says what happened.
            swap.update(by=event.get("kind"), result="done", period=event.get("period"), lost_by=lost.get("kind"),
                        lost_at_period=lost.get("period"), lost_to_id=lost.get("to"))
            return [Say(f"deploy/launch: swap done: id {swap['from_id']} ({swap['from_kind']}) -> id {swap['to_id']} "
                        f"({swap['to']}) by {event.get('kind')} at period {event.get('period')}; then id {swap['to_id']} "
                        f"lost control by {lost.get('kind')} at period {lost.get('period')} to id {lost.get('to')}, so "
                        f"every controller keeps running"), WritePids()]
        if event is not None and (keep_old or (live.get("active_controller") == swap["to_id"] and
                                               live.get("periods", 0) >= event["period"] + event.get("blend_periods", 0))):
            actions = []
            if not keep_old:
                actions += [StopController(c.name) for c in controllers if c.id == swap["from_id"] and c.running]
            swap.update(by=event.get("kind"), result="done", period=event.get("period"))
            actions.append(Say(f"deploy/launch: swap done: id {swap['from_id']} ({swap['from_kind']}) -> "
                               f"id {swap['to_id']} ({swap['to']}) by {event.get('kind')} at period {event.get('period')}, "
                               f"torque step {event.get('torque_step')}; "
                               + ("the old one stays a standby" if keep_old else "stopped the old process")))
            actions.append(WritePids())
            return actions
        process = next((c for c in controllers if c.name == swap["_process"]), None)
        if process is not None and not process.running:
            swap["result"] = f"failed: the new controller ended ({describe_exit(process.exit_code)})"
            return []
        if now - swap["_started_wall"] > self.timeout_s:
            if keep_old:
                swap["result"] = "failed: not promoted within the timeout"
                return []
            swap["result"] = "failed: not promoted within the timeout; stopped the new controller"
            return [StopController(swap["_process"])]
        return []

    def _close(self, say=True):
        swap, self.current = self.current, None
        actions = []
        if say and swap["result"] != "done":
            actions.append(Say(f"deploy/launch: swap to {swap.get('to', swap.get('switch_to'))} {swap['result']}",
                               error=True))
        summary = _summary(swap)
        self.done.append(summary)
        if swap.get("_reply"):
            actions.append(Reply(swap["_reply"], summary))
        return actions


def free_id(ids, controllers):
    """The first accepted id no running controller has, or None."""
    used = {c.id for c in controllers if c.running}
    return next((candidate for candidate in ids if candidate not in used), None)


def kind_of(controllers, controller_id):
    """The kind of the controller that last had `controller_id`, '?' when none had it."""
    return next((c.kind for c in reversed(controllers) if c.id == controller_id), "?")
