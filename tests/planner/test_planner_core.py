"""ActionSelector: sampling, the feasibility gate and its re-asks, selection, variants."""

from __future__ import annotations

import math

import pytest

from ialp.augment import PlanningContext
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm.scripted import ScriptedBackend
from ialp.pddl import Atom, GroundAction, State, semantics_for
from ialp.planner import ActionSelector, PlannerConfig, planner_config
from ialp.tasks import get_task


@pytest.fixture()
def task():
    return get_task("place_box")


def ctx_at(task, steps: int) -> PlanningContext:
    sem = semantics_for(task.domain, tuple(sorted(set(task.objects))))
    state = task.init
    for a in task.reference_plan[:steps]:
        state = sem.apply(state, a)
    names = {o.name for o in task.relevant_objects()}
    shown = State.of(a for a in state.atoms if set(a.args) <= names)
    return PlanningContext(
        task.instruction, task.domain, task.relevant_objects(), shown, task.goal, "none yet"
    )


def test_argmax_of_summed_logprob_among_gate_passing(task):
    ctx = ctx_at(task, 0)  # only move is possible
    replies = [["(move paper_box)", "(grasp paper_box)", "(move black_table)", "(stop)"]]
    lp = {"(move paper_box)": -3.0, "(grasp paper_box)": -0.1, "(move black_table)": -1.0}
    be = ScriptedBackend(replies, logprobs={**lp, "(stop)": -0.2})
    d = ActionSelector(be, planner_config("paper")).decide(ctx)
    assert d.action == GroundAction("move", ("black_table",))
    verdicts = {c.text: c.verdict for c in d.candidates}
    assert verdicts["(grasp paper_box)"] == "infeasible"
    assert verdicts["(stop)"] == "stop-before-goal"
    grasp = next(c for c in d.candidates if c.text == "(grasp paper_box)")
    assert "(at paper_box) is false" in grasp.reason
    assert math.isclose(sum(lp for _, lp in grasp.tokens), grasp.logprob, abs_tol=1e-9)
    assert d.llm_calls == 1 and d.rounds == 1


def test_no_optimal_selection_takes_first_passing_sample(task):
    ctx = ctx_at(task, 0)
    replies = [["(grasp paper_box)", "(move paper_box)", "(move black_table)", "(stop)"]]
    be = ScriptedBackend(replies, logprobs={"(move paper_box)": -5.0, "(move black_table)": -0.1})
    cfg = planner_config("paper", variant="no-optimal-selection")
    d = ActionSelector(be, cfg).decide(ctx)
    assert d.action == GroundAction("move", ("paper_box",))


def test_gate_reasks_with_failed_preconditions_then_alerts(task):
    ctx = ctx_at(task, 0)
    be = ScriptedBackend([["(grasp paper_box)"], ["garbage words"], ["(place paper_box)"]])
    cfg = planner_config("paper", k=1, max_rounds=3)
    d = ActionSelector(be, cfg).decide(ctx)
    assert d.action == GroundAction("alert")
    assert d.rounds == 3 and d.llm_calls == 3
    assert [c.verdict for c in d.candidates] == ["infeasible", "unparseable", "unparseable"]
    assert "takes 2 argument" in d.candidates[2].reason
    # the second prompt names the failed preconditions of the first answer
    second = be.calls[1].prompt
    assert "(at paper_box) is false" in second[-1].content
    assert second[-2].role == "assistant" and second[-2].content == "(grasp paper_box)"


def test_stop_passes_only_at_goal_and_noop_rejected(task):
    ctx = ctx_at(task, 6)  # after place: goal holds
    be = ScriptedBackend([["(stop)", "(scan black_table)"]])
    d = ActionSelector(be, planner_config("paper", k=2)).decide(ctx)
    assert d.action == GroundAction("stop")
    ctx3 = ctx_at(task, 2)  # holding? no: after scan, before grasp; scan again is infeasible
    be = ScriptedBackend([["(adjust paper_box)", "(grasp paper_box)"]])
    d = ActionSelector(be, planner_config("paper", k=2)).decide(ctx3)
    assert d.action == GroundAction("grasp", ("paper_box",))


def test_noop_rejection_is_switchable(task):
    ctx = ctx_at(task, 2)
    be = ScriptedBackend([["(reach paper_box)"]])
    d = ActionSelector(be, planner_config("paper", k=1, max_rounds=1)).decide(ctx)
    assert d.candidates[0].verdict == "no-op" and d.action.name == "alert"
    be = ScriptedBackend([["(reach paper_box)"]])
    cfg = planner_config("paper", k=1, max_rounds=1, reject_noop=False)
    assert ActionSelector(be, cfg).decide(ctx).action == GroundAction("reach", ("paper_box",))


def test_prose_around_an_action_is_read_and_recorded(task):
    ctx = ctx_at(task, 0)
    be = ScriptedBackend([["The next action is (move paper_box)."]])
    d = ActionSelector(be, planner_config("paper", k=1)).decide(ctx)
    assert d.action == GroundAction("move", ("paper_box",))
    assert d.candidates[0].text.startswith("The next action is")


def test_no_feasibility_hides_grounding_predicates_and_checks_only_form(task):
    ctx = ctx_at(task, 0)
    be = ScriptedBackend([["(grasp paper_box)"]])
    d = ActionSelector(be, planner_config("paper", k=1, variant="no-feasibility")).decide(ctx)
    assert d.action == GroundAction("grasp", ("paper_box",))  # not executable, not checked
    init = d.problem.split("(:init")[1].split("(:goal")[0]
    for pred in task.domain.with_role("grounding"):
        assert f"({pred} " not in init
    assert "(on paper_box wooden_table)" in init


def test_exhaustive_scores_every_passing_action_in_one_call(task):
    ctx = ctx_at(task, 0)
    be = ScriptedBackend([])
    d = ActionSelector(be, planner_config("paper", selection="exhaustive")).decide(ctx)
    assert d.llm_calls == 1 and be.calls[0].method == "score"
    options = {str(c.action) for c in d.candidates}
    assert options == {"(move paper_box)", "(move wooden_table)", "(move black_table)", "(alert)"}
    best = max(d.candidates, key=lambda c: c.logprob)
    assert d.action == best.action


def test_saycan_product_prefers_goal_progress(task):
    ctx = ctx_at(task, 4)  # holding the box at the black table: scanning it is the way on
    be = ScriptedBackend([], logprobs={"(move wooden_table)": -1.0, "(scan black_table)": -7.0})
    cfg = planner_config("paper", selection="exhaustive", score="saycan")
    d = ActionSelector(be, cfg).decide(ctx)
    assert d.action == GroundAction("scan", ("black_table",))
    comp = {str(c.action): c.components for c in d.candidates}
    assert comp["(scan black_table)"]["progress"] == 1.0  # the best h_add among candidates
    assert comp["(move wooden_table)"]["progress"] < math.exp(-4)
    for c in d.candidates:
        assert set(c.components) == {"p_llm", "feasibility", "progress", "h"}
        assert math.isclose(
            c.score, c.logprob + math.log(c.components["progress"]), rel_tol=1e-9, abs_tol=1e-9
        )
    # with the paper's score the LLM alone decides
    d = ActionSelector(be, planner_config("paper", selection="exhaustive")).decide(ctx)
    assert d.action == GroundAction("move", ("wooden_table",))


def test_classical_variant_needs_no_llm_and_follows_the_oracle(task):
    ctx = ctx_at(task, 2)
    d = ActionSelector(None, planner_config("paper", variant="classical")).decide(ctx)
    assert d.action == GroundAction("grasp", ("paper_box",)) and d.llm_calls == 0
    unreachable = PlanningContext(
        ctx.instruction, ctx.domain, ctx.objects, ctx.state.without(["find"]), ctx.goal
    )
    unreachable = PlanningContext(
        ctx.instruction,
        ctx.domain,
        ctx.objects,
        State.of(a for a in ctx_at(task, 0).state.atoms if a.predicate != "find"),
        ctx.goal,
    )
    d = ActionSelector(None, planner_config("paper", variant="classical")).decide(unreachable)
    assert d.action == GroundAction("alert")


def test_constrained_sampling_passes_a_grammar_over_the_objects(task):
    ctx = ctx_at(task, 0)
    be = ScriptedBackend([["(move paper_box)"]])
    ActionSelector(be, planner_config("paper", k=1, constrained=True)).decide(ctx)
    grammar = be.calls[0].kwargs["grammar"]
    assert '"paper_box"' in grammar and '"(grasp"' in grammar and "wooden_table" in grammar


def test_config_errors_name_what_is_accepted():
    with pytest.raises(UnknownNameError, match="did you mean 'no-feasibility'"):
        PlannerConfig(variant="no-feasability")
    with pytest.raises(ConfigError):
        planner_config("paper", bogus=1)
    with pytest.raises(ConfigError, match="needs an LLM"):
        ActionSelector(None, planner_config("paper"))


def test_labels_say_what_differs_from_the_paper():
    assert planner_config("paper").label() == "ialp"
    assert "saycan-product" in planner_config("llm").label()
    assert planner_config("default").label() == "heuristic (h_add, no LLM)"
    assert planner_config("paper", variant="classical").label() == "classical (oracle)"


def test_atom_type_is_shared(task):
    assert Atom("on", ("paper_box", "wooden_table")) in task.init
