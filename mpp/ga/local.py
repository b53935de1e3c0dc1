"""The moves of a Pareto local search: one planning decision each, several genes at once.

The paper's operators change one gene at a time, but many plans differ from their
neighbours on the front by a *move* that changes several genes together: a task handed to
another UAV must also be placed among that UAV's tasks in the order, and the UAV may need
another GCS (instance 5: moving a task onto a UAV whose GCS is full or too far). The
moves, each keeping the chromosome inside the `GeneSpace`:

- *relocate*: one UAV slot of a task goes to another capable UAV (or stays on its UAV),
  and the task is placed in the order just before one of that UAV's tasks or after its
  last one (every gap of its sequence); the slot keeps its profile and sensor where the
  new UAV has them (else the first valid ones), and the new UAV gets a GCS that can take
  it when its own cannot (see `gcs_for`);
- *profile*: one leg or return profile changed to another of the UAV's;
- *sensor*: one sensor changed to another valid one;
- *gcs*: one flying UAV's GCS changed to another that accepts its type;
- *swap*: two UAVs, one of them flying, exchange their roles (`swap_uav_roles`), and their
  GCSs when each accepts the other's type.

`moves` lists them as small tuples in a fixed order (a search over them is deterministic)
and `apply_move` makes one, so a search on a large mission can sample a few of them
without building every neighbour. Changes to the same value are left out.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Callable, Sequence

from mpp.ga.decode import Decoder
from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.ga.operators import set_slot, swap_uav_roles

Move = tuple
"""One move: ``("relocate", t, k, v, gap, fast)``, ``("profile", t, k, p)``,
``("sensor", t, k, s)``, ``("return", u, p)``, ``("gcs", u, g)`` or ``("swap", u, v)``;
`apply_move` makes its chromosome."""


def moves(ch: Chromosome, space: GeneSpace,
          sequences: Sequence[Sequence[int]]) -> list[Move]:
    """Every move of ``ch`` (see the module docstring), in a fixed order; ``sequences``
    are ``ch``'s decoded UAV sequences."""
    out: list[Move] = []
    for t in range(space.n_tasks):
        for k, u in enumerate(ch.uavs[t]):
            for v in space.capable[t]:
                if v == u or v not in ch.uavs[t]:
                    gaps = len(sequences[v]) + (0 if t in sequences[v] else 1)
                    out += [("relocate", t, k, v, gap, fast) for gap in range(gaps)
                            for fast in (False, True)]
            out += [("profile", t, k, p) for p in space.profiles[u] if p != ch.profiles[t][k]]
            out += [("sensor", t, k, s) for s in space.sensors[t][u] if s != ch.sensors[t][k]]
    for u in range(space.n_uavs):
        if sequences[u]:
            out += [("return", u, p) for p in space.profiles[u] if p != ch.returns[u]]
            out += [("gcs", u, g) for g in space.gcss[u] if g != ch.gcs[u]]
        out += [("swap", u, v) for v in range(u + 1, space.n_uavs)
                if sequences[u] or sequences[v]]
    return out


def apply_move(ch: Chromosome, space: GeneSpace, sequences: Sequence[Sequence[int]],
               move: Move) -> Chromosome:
    """The chromosome ``move`` makes of ``ch`` (a new one, without fitness)."""
    kind, *args = move
    if kind == "relocate":
        t, k, v, gap, fast = args
        return relocate(ch, space, sequences, t, k, v, gap, fast=fast)
    if kind in ("profile", "sensor"):
        t, k, value = args
        u = ch.uavs[t][k]
        if kind == "profile":
            return _with_slot(ch, t, k, u, value, ch.sensors[t][k])
        return _with_slot(ch, t, k, u, ch.profiles[t][k], value)
    nb = _copy(ch)
    if kind == "swap":
        u, v = args
        swap_uav_roles(nb, space, u, v)
        if nb.gcs[u] in space.gcss[v] and nb.gcs[v] in space.gcss[u]:
            nb.gcs[u], nb.gcs[v] = nb.gcs[v], nb.gcs[u]
        return nb
    u, value = args
    if kind == "return":
        nb.returns[u] = value
    else:
        nb.gcs[u] = value
    return nb


def relocate(ch: Chromosome, space: GeneSpace, sequences: Sequence[Sequence[int]], t: int,
             k: int, v: int, gap: int, *, fast: bool = False) -> Chromosome:
    """``ch`` with slot ``k`` of task ``t`` flown by UAV ``v``, and ``t`` placed in the order
    before ``seq[gap]`` (after ``seq[-1]`` when ``gap == len(seq)``), ``seq`` being ``v``'s
    sequence without ``t``. ``v``'s GCS is replaced by `gcs_for` when it cannot take it.

    With ``fast``, ``v`` flies every leg and its return at its fastest profile: the time an
    inserted task takes is often what a fixed window after it lacks (the profile moves
    can then slow single legs down again).
    """
    u = ch.uavs[t][k]
    seq = [x for x in sequences[v] if x != t]
    speeds = space.instance.uavs[v].profiles
    quick = max(space.profiles[v], key=lambda p: speeds[p].speed_kt)
    profile = ch.profiles[t][k] if ch.profiles[t][k] in space.profiles[v] \
        else space.profiles[v][0]
    if fast:
        profile = quick
    sensor = ch.sensors[t][k] if ch.sensors[t][k] in space.sensors[t][v] \
        else space.sensors[t][v][0]
    nb = _with_slot(ch, t, k, v, profile, sensor)
    order = [x for x in nb.order if x != t]
    if gap < len(seq):
        order.insert(order.index(seq[gap]), t)
    elif seq:
        order.insert(order.index(seq[-1]) + 1, t)
    else:
        order.insert(ch.order.index(t), t)
    nb.order = order
    if fast:
        for x in seq:
            j = nb.uavs[x].index(v)
            nb.profiles[x] = (*nb.profiles[x][:j], quick, *nb.profiles[x][j + 1:])
        nb.returns[v] = quick
    if v != u:
        flying = {w for w, s in enumerate(sequences) if s and (w != u or len(s) > 1)} | {v}
        nb.gcs[v] = gcs_for(space, nb, v, flying)
    return nb


def gcs_for(space: GeneSpace, ch: Chromosome, v: int, flying: set[int]) -> int:
    """A GCS for UAV ``v`` in ``ch``: its own when that one covers ``v``'s base and tasks
    and has room among the ``flying`` UAVs' GCS genes, else the first GCS (by index) that
    accepts ``v``'s type and does, else its own. Coverage is checked on the base and the
    task points, not on the path vertices (those depend on the sequence)."""
    inst = space.instance
    geo = inst.geometry
    base = int(geo.base_point[v])
    tasks = [t for t in range(space.n_tasks) if v in ch.uavs[t]]
    load = Counter(ch.gcs[w] for w in flying if w != v)

    def fits(g: int) -> bool:
        return (load[g] < inst.gcss[g].max_uavs and bool(geo.point_covered[g, base])
                and all(geo.task_covered[g, t] for t in tasks))

    if fits(ch.gcs[v]):
        return ch.gcs[v]
    return next((g for g in space.gcss[v] if fits(g)), ch.gcs[v])


def _with_slot(ch: Chromosome, t: int, k: int, v: int, profile: str,
               sensor: str) -> Chromosome:
    """A copy of ``ch`` (no fitness) whose slot ``k`` of task ``t`` is ``(v, profile,
    sensor)``."""
    nb = _copy(ch)
    set_slot(nb, t, k, v, profile, sensor)
    return nb


def _copy(ch: Chromosome) -> Chromosome:
    nb = ch.copy()
    nb.fitness = None
    return nb


class ParetoLocalSearch:
    """Walks the `moves` of front members, a budget of new neighbours per call.

    Each member's moves are shuffled once (with the caller's ``rng``) and consumed in that
    order over successive calls, so no move is drawn twice; a member whose moves are all
    used up is *explored* and never walked again. Moves that give a chromosome already
    known (``known(key)``) or already drawn are skipped without using the budget.
    """

    def __init__(self, decoder: Decoder) -> None:
        self.decoder = decoder
        self.space = decoder.space
        self.explored: set[tuple] = set()
        self._pending: dict[tuple, tuple[tuple[tuple[int, ...], ...], list[Move]]] = {}

    def step(self, members: Sequence[Chromosome], budget: int, known: Callable[[tuple], bool],
             rng: random.Random) -> list[Chromosome]:
        """Up to ``budget`` new neighbours of the unexplored ``members``, an equal share
        each (what a member cannot use goes to the next ones)."""
        keys = [m.key() for m in members]
        todo = [(m, k) for m, k in zip(members, keys, strict=True) if k not in self.explored]
        keys = set(keys)
        self._pending = {k: v for k, v in self._pending.items() if k in keys}
        out: list[Chromosome] = []
        drawn: set[tuple] = set()
        for i, (member, key) in enumerate(todo):
            if key not in self._pending:
                seqs = self.decoder.sequences(member)
                options = moves(member, self.space, seqs)
                rng.shuffle(options)
                self._pending[key] = (seqs, options)
            seqs, options = self._pending[key]
            share = (budget - len(out)) // (len(todo) - i)
            taken = 0
            while options and taken < share:
                nb = apply_move(member, self.space, seqs, options.pop())
                nk = nb.key()
                if nk in drawn or known(nk):
                    continue
                drawn.add(nk)
                out.append(nb)
                taken += 1
            if not options:
                self.explored.add(key)
                del self._pending[key]
        return out
