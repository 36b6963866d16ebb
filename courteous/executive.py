"""Executive: continuous execution of a synthesized automaton (article, "Execution").

The automaton decides discretely; the car's continuous pose decides when a transition is
taken. Start: a linear search for a state whose inputs equal the sensed inputs and whose
policy domain contains the car's pose (the initial states first, then all states). Each
step: read the inputs; list the successors of the current state whose inputs equal them
(in the automaton's order); take the first whose policy domain contains the pose;
otherwise stay while the pose is still in the current policy's domain; otherwise, when
the car crossed into a successor's domain during the last step, take that transition a
step late (`Executive.step`); otherwise raise the
error flag: halt the car, report the reason, and request a new plan (a `replan` callback
may hand back another automaton; replanning from the current pose is the same linear
search again). While the flag is up the car stays halted and every step retries the plan
(calling `replan` again, so a callback that synthesizes should cache its result). A
`Decision` with ``error=True`` always has ``stop=True``; ``replanned=True`` says a
consistent state was found again (execution continues from it at the next step).

Only `courteous.gr1.automaton.Automaton` is read (plain data, no BDD import). The policy
domain test is a callable ``in_domain(policy_name, pose) -> bool`` so the executive knows
nothing about tubes. Inputs that the automaton does not declare are ignored.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

from courteous.errors import ConfigError
from courteous.gr1.automaton import Automaton, State

Pose = tuple[float, float, float]
Inputs = Mapping[str, bool | int]
InDomain = Callable[[str, Pose], bool]
Replan = Callable[[Pose, Inputs], Automaton | None]


@dataclass(frozen=True)
class Decision:
    """What the executive outputs for one step.

    state: current automaton state id (None while no consistent state exists);
    previous: the state before this step; transitioned: a successor was taken this step;
    policy: active policy name (None while in error without a state); stop, signal_l,
    signal_r: the automaton's outputs (stop is forced True while in error); error: the error
    flag; reason: why the flag is up; replanned: a new state was found by replanning this step;
    held: the car stays in its state but stops because every successor consistent with the
    inputs stops (see `Executive.step`).
    """

    state: int | None
    previous: int | None
    transitioned: bool
    policy: str | None
    stop: bool
    signal_l: bool
    signal_r: bool
    error: bool = False
    reason: str | None = None
    replanned: bool = False
    held: bool = False


class Executive:
    """Run one automaton for one car (see module docstring).

    automaton: the explicit strategy; in_domain: policy domain test; policy_names: maps the
    automaton's integer policy value to a policy name (default:
    ``automaton.value_names[policy_var]``, else ``str(value)``); replan: called with
    (pose, inputs) when the error flag is raised; may return a new automaton to search in;
    the output names default to the article's (policy, stop, signalL, signalR).
    """

    def __init__(self, automaton: Automaton, in_domain: InDomain,
                 policy_names: Sequence[str] | None = None, replan: Replan | None = None,
                 policy_var: str = "policy", stop_var: str = "stop",
                 signal_l_var: str = "signalL", signal_r_var: str = "signalR") -> None:
        self.in_domain = in_domain
        self.replan = replan
        self.policy_var = policy_var
        self.stop_var = stop_var
        self.signal_l_var = signal_l_var
        self.signal_r_var = signal_r_var
        self._explicit_names = tuple(policy_names) if policy_names is not None else None
        self._set_automaton(automaton)
        self.state: int | None = None
        self.error: bool = False
        self.reason: str | None = None
        self._last: tuple | None = None      # (what `_decision` got, its decision)
        self._inputs: Inputs | None = None   # the last step's inputs (`step`)

    def _set_automaton(self, automaton: Automaton) -> None:
        if self.policy_var not in {v.name for v in automaton.outputs}:
            raise ConfigError(f"automaton has no output {self.policy_var!r}; outputs are "
                              f"{[v.name for v in automaton.outputs]}")
        self.automaton = automaton
        names = self._explicit_names
        if names is None:
            names = automaton.value_names.get(self.policy_var)
        self.policy_names = tuple(names) if names is not None else None
        self._input_names = tuple(v.name for v in automaton.inputs)
        self._succ: dict[tuple, list[tuple[int, State]]] = {}

    def policy_of(self, state: State) -> str:
        """Return the policy name active in `state`."""
        value = int(state.outputs[self.policy_var])
        if self.policy_names is None:
            return str(value)
        if not 0 <= value < len(self.policy_names):
            raise ConfigError(f"policy value {value} outside the {len(self.policy_names)} "
                              "policy names")
        return self.policy_names[value]

    def _consistent(self, state: State, inputs: Inputs) -> bool:
        for name in self._input_names:
            if name not in inputs:
                raise ConfigError(f"input {name!r} not sensed; sensed: {sorted(inputs)}")
            ref = state.inputs.get(name)
            if ref is not None and int(ref) != int(inputs[name]):
                return False
        return True

    def _successors(self, state: int, inputs: Inputs) -> list[tuple[int, State]]:
        """Return (id, state) of the successors of `state` consistent with `inputs`, in the
        automaton's order (memoised per state and input valuation)."""
        if not self.automaton.states[state].successors:
            return []
        try:
            key = (state, *(int(inputs[n]) for n in self._input_names))
        except KeyError:
            missing = next(n for n in self._input_names if n not in inputs)
            raise ConfigError(f"input {missing!r} not sensed; sensed: {sorted(inputs)}") from None
        hit = self._succ.get(key)
        if hit is None:
            states = self.automaton.states
            hit = self._succ[key] = [(j, states[j]) for j in states[state].successors
                                     if self._consistent(states[j], inputs)]
        return hit

    def find_state(self, pose: Pose, inputs: Inputs,
                   among: Sequence[int] | None = None) -> int | None:
        """Return the first state (in `among`, default all) consistent with pose and inputs."""
        ids = range(len(self.automaton.states)) if among is None else among
        for i in ids:
            s = self.automaton.states[i]
            if self._consistent(s, inputs) and self.in_domain(self.policy_of(s), pose):
                return i
        return None

    def _decision(self, previous: int | None, transitioned: bool,
                  replanned: bool = False) -> Decision:
        if self.state is None:
            return Decision(None, previous, False, None, True, False, False, self.error,
                            self.reason, replanned)
        key = (self.automaton, self.state, previous, transitioned, self.error, self.reason,
               replanned)
        last = self._last
        if last is not None and last[0] == key:
            return last[1]          # staying in a state: the same decision as the last step
        s = self.automaton.states[self.state]
        out = s.outputs
        d = Decision(self.state, previous, transitioned, self.policy_of(s),
                     bool(out.get(self.stop_var, False)) or self.error,
                     bool(out.get(self.signal_l_var, False)),
                     bool(out.get(self.signal_r_var, False)),
                     self.error, self.reason, replanned)
        self._last = (key, d)
        return d

    def start(self, pose: Pose, inputs: Inputs) -> Decision:
        """Find the initial state (initial states first, then all); error flag if none."""
        found = self.find_state(pose, inputs, self.automaton.initial)
        if found is None:
            found = self.find_state(pose, inputs)
        self.state = found
        if found is None:
            self.error, self.reason = True, "no state consistent with the initial pose and inputs"
        else:
            self.error, self.reason = False, None
        return self._decision(None, False)

    def step(self, pose: Pose, inputs: Inputs) -> Decision:
        """Advance one time step from the sensed inputs and the current pose.

        One refinement of the article's rule "otherwise stay": while the car stays in its
        state because no successor consistent with the inputs has the pose in its domain,
        its ``stop`` output is that of those successors (the discrete run would already be
        in one of them, and the specs tie ``stop`` to ``hazard``): it stops if every such
        successor stops, and it moves on if one of them does not. Without the first, a
        strategy that answers a hazard with "stop in the next policy" would let the car run
        a red light while it has not reached that policy's domain; without the second, a
        car that stopped in a state whose successors (once the hazard is gone) all lie in
        the next policy would stand still forever, since only driving on in its current
        policy brings it into their domains.

        Another: when the pose has left the current policy's domain and no successor
        consistent with the inputs holds it, but a successor consistent with the last
        step's inputs does (the car crossed into the next cell during the last step, and
        a hazard came on as it did), that transition is taken a step late and this step's
        rule applied from there: still a run of the automaton, on the inputs as they came.
        """
        previous = self.state
        last, self._inputs = self._inputs, inputs
        if self.state is None or self.error:
            return self._retry(pose, inputs, previous)
        d = self._advance(pose, inputs, previous)
        if d is not None:
            return d
        cur = self.automaton.states[self.state]
        if last is not None:
            for j, mid in self._successors(self.state, last):
                if self.in_domain(self.policy_of(mid), pose):
                    self.state = j
                    d = self._advance(pose, inputs, previous)
                    if d is not None:
                        return replace(d, transitioned=True) if not d.transitioned else d
                    self.state = cur.id
                    break
        self.error = True
        self.reason = (f"pose outside the domain of policy {self.policy_of(cur)!r} (state "
                       f"{cur.id}) and of every successor consistent with the inputs")
        decision = self._decision(previous, False)
        if self._request_plan(pose, inputs):
            decision = replace(decision, replanned=True)
        return decision

    def _advance(self, pose: Pose, inputs: Inputs, previous: int | None) -> Decision | None:
        """Apply one step's rule from the current state (`step`): the first successor
        consistent with the inputs whose domain holds the pose, else stay while the current
        policy's domain holds it; None when neither does."""
        cur = self.automaton.states[self.state]
        consistent = []
        for j, nxt in self._successors(self.state, inputs):
            if self.in_domain(self.policy_of(nxt), pose):
                self.state = j
                return self._decision(previous, True)
            consistent.append(nxt)
        if self.in_domain(self.policy_of(cur), pose):
            d = self._decision(previous, False)
            if consistent:
                want = all(bool(n.outputs.get(self.stop_var, False)) for n in consistent)
                if want != d.stop:
                    d = replace(d, stop=want, held=want)
            return d
        return None

    def switch(self, automaton: Automaton, pose: Pose, inputs: Inputs) -> Decision | None:
        """Hand the car over to another automaton over the same policies (another search
        area's parking automaton): its first state consistent with the inputs whose policy
        is the current one and holds the pose, else its first consistent state whose policy
        holds the pose. Return that state's decision, or None, changing nothing, when it
        has no such state."""
        if self.state is None or self.error:
            return None
        current = self.policy_of(self.automaton.states[self.state])
        old = (self.automaton, self.policy_names, self._input_names, self._succ)
        self._set_automaton(automaton)
        states = automaton.states
        same = [i for i in range(len(states)) if self.policy_of(states[i]) == current]
        found = self.find_state(pose, inputs, same)
        if found is None:
            found = self.find_state(pose, inputs)
        if found is None:
            self.automaton, self.policy_names, self._input_names, self._succ = old
            return None
        self.state = found
        self._last = None
        return self._decision(None, False, replanned=True)   # no state before it in this one

    def _request_plan(self, pose: Pose, inputs: Inputs) -> bool:
        if self.replan is not None:
            new = self.replan(pose, inputs)
            if new is not None:
                self._set_automaton(new)
                self.state = None       # an old state id means nothing in the new automaton
        found = self.find_state(pose, inputs)
        if found is None:
            return False
        self.state = found
        self.error, self.reason = False, None
        return True

    def _retry(self, pose: Pose, inputs: Inputs, previous: int | None) -> Decision:
        reason = self.reason
        if self._request_plan(pose, inputs):
            return self._decision(previous, False, replanned=True)
        self.reason = reason
        return self._decision(previous, False)
