"""The paper's crossover and mutation operators keep chromosomes valid."""

from __future__ import annotations

import random

import pytest
from ga_support import load_pair
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.ga import operators as op
from mpp.ga.encoding import Chromosome, GeneSpace

SPACES = {name: GeneSpace.from_instance(load_pair(name)[0]) for name in ("tiny", "allen")}

CROSSOVERS = [op.cx_two_point_tasks, op.cx_pmx_order, op.cx_two_point_uavs, op.cx_chromosome]
MUTATIONS = {
    "mut_uniform_tasks": lambda ch, sp, rng: op.mut_uniform_tasks(ch, sp, rng, 1.0),
    "mut_insert_order": lambda ch, sp, rng: op.mut_insert_order(ch, rng),
    "mut_uniform_uavs": lambda ch, sp, rng: op.mut_uniform_uavs(ch, sp, rng, 1.0),
    "mut_chromosome": lambda ch, sp, rng: op.mut_chromosome(ch, sp, rng, 0.5),
    "mut_swap_uavs": lambda ch, sp, rng: op.mut_swap_uavs(ch, sp, rng),
}


class Scripted(random.Random):
    """A generator whose ``randint`` and ``sample`` return scripted values."""

    def __init__(self, ints=(), samples=()) -> None:
        super().__init__(0)
        self.ints, self.samples = list(ints), list(samples)

    def randint(self, a: int, b: int) -> int:
        v = self.ints.pop(0)
        assert a <= v <= b
        return v

    def sample(self, population, k):
        return self.samples.pop(0)


@settings(max_examples=80, deadline=None)
@given(name=st.sampled_from(sorted(SPACES)), seed=st.integers(0, 2**32),
       index=st.integers(0, len(CROSSOVERS) - 1))
def test_crossovers_keep_children_valid(name: str, seed: int, index: int) -> None:
    """Every crossover turns two valid parents into two valid children."""
    space, rng = SPACES[name], random.Random(seed)
    a, b = space.random(rng), space.random(rng)
    c, d = CROSSOVERS[index](a.copy(), b.copy(), rng)
    assert space.problems(c) == [] and space.problems(d) == []


@settings(max_examples=80, deadline=None)
@given(name=st.sampled_from(sorted(SPACES)), seed=st.integers(0, 2**32),
       which=st.sampled_from(sorted(MUTATIONS)))
def test_mutations_keep_chromosomes_valid(name: str, seed: int, which: str) -> None:
    """Every mutation, at high rates, leaves a valid chromosome."""
    space, rng = SPACES[name], random.Random(seed)
    ch = space.random(rng)
    (out,) = MUTATIONS[which](ch, space, rng)
    assert out is ch and space.problems(ch) == []


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32))
def test_task_crossover_moves_task_genes_together(seed: int) -> None:
    """Parts 1, 4 and 5 are cut at the same points: each task's UAVs, profiles and
    sensors come from one parent, and the two children share out the parents' genes."""
    space, rng = SPACES["allen"], random.Random(seed)
    a, b = space.random(rng), space.random(rng)
    c, d = op.cx_two_point_tasks(a.copy(), b.copy(), rng)

    def triple(ch: Chromosome, t: int) -> tuple:
        return ch.uavs[t], ch.profiles[t], ch.sensors[t]

    for t in range(space.n_tasks):
        assert {triple(c, t), triple(d, t)} == {triple(a, t), triple(b, t)}
        assert triple(c, t) in (triple(a, t), triple(b, t))


def test_pmx_matches_the_textbook_example() -> None:
    """PMX of Goldberg's example (cuts after 3 and 7) gives the textbook children."""
    p1 = [v - 1 for v in (1, 2, 3, 4, 5, 6, 7, 8, 9)]
    p2 = [v - 1 for v in (4, 5, 2, 1, 8, 7, 6, 9, 3)]
    c1, c2 = op.pmx(p1, p2, Scripted(ints=[3, 6]))
    assert [v + 1 for v in c1] == [4, 2, 3, 1, 8, 7, 6, 5, 9]
    assert [v + 1 for v in c2] == [1, 8, 2, 4, 5, 6, 7, 9, 3]


@pytest.mark.parametrize(("positions", "expected"), [
    ((1, 3), [0, 1, 3, 2, 4]),
    ((3, 1), [0, 2, 3, 1, 4]),
])
def test_insert_mutation_moves_second_next_to_first(positions, expected) -> None:
    """Insert mutation puts the value at the second position right after the first."""
    space = SPACES["allen"]
    ch = space.random(random.Random(1))
    ch.order = [0, 1, 2, 3, 4]
    op.mut_insert_order(ch, Scripted(samples=[list(positions)]))
    assert ch.order == expected


def test_two_point_uav_crossover_swaps_gcs_and_return_together() -> None:
    """Parts 3 and 6 exchange the same UAV positions between the parents."""
    space, rng = SPACES["allen"], random.Random(5)
    a, b = space.random(rng), space.random(rng)
    c, d = op.cx_two_point_uavs(a.copy(), b.copy(), Scripted(ints=[1, 2]))
    assert c.gcs == a.gcs[:1] + b.gcs[1:3] + a.gcs[3:]
    assert c.returns == a.returns[:1] + b.returns[1:3] + a.returns[3:]
    assert d.gcs == b.gcs[:1] + a.gcs[1:3] + b.gcs[3:]


def test_swap_uavs_exchanges_the_roles_of_two_uavs() -> None:
    """mut_swap_uavs moves every task of one UAV to the other (and back) when both can
    perform it, leaving the other tasks alone."""
    space = SPACES["tiny"]
    rng = random.Random(5)
    for _ in range(50):
        ch = space.random(rng)
        before = ch.copy()
        scripted = Scripted(samples=[[0, 1]])
        scripted.seed(1)
        (out,) = op.mut_swap_uavs(ch, space, scripted)
        assert space.problems(out) == []
        for t in range(space.n_tasks):
            old, new = set(before.uavs[t]), set(out.uavs[t])
            if (0 in old) != (1 in old) and {0, 1} <= set(space.capable[t]):
                assert new == old ^ {0, 1}
            else:
                assert new == old
