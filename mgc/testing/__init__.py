"""Public hypothesis strategies for mgc: instances and assignments for property tests.

Use them to test your own solver or analysis code against mgc's contracts::

    from hypothesis import given
    import mgc
    from mgc.testing import instances, assignments

    @given(instances().flatmap(lambda inst: assignments(inst).map(lambda a: (inst, a))))
    def test_value_is_at_most_total_weight(case):
        inst, a = case
        assert mgc.evaluate(inst, a) <= inst.total_weight + 1e-9

The strategies are small by default (at most 4 robots, 3 trajectories each, 6 targets:
brute force is instant) and are built to reach the edge cases that break MGC code: exact
ties (qualities drawn mostly from a few values such as 1, 0.5 and 0), explicit zero
qualities, robots with a single trajectory, empty trajectories, instances with no targets,
and targets shared by several robots. They shrink towards one robot with one empty
trajectory and no targets, and qualities towards 1.0.

Arguments are validated when the strategy is built (not when it is first drawn from): a bad
range raises :class:`InvalidStrategyArgument`, which is both a
:class:`hypothesis.errors.InvalidArgument` and a :class:`ValueError`
(:class:`mgc.errors.InvalidArgumentError`).

This module needs the ``hypothesis`` package (part of mgc's ``test`` extra).
"""

from mgc.testing.strategies import (InvalidStrategyArgument, assignments, generated,
                                    instance_and_assignment, instances, qualities)

__all__ = ["instances", "assignments", "instance_and_assignment", "qualities", "generated",
           "InvalidStrategyArgument"]
