"""Percepts that could not look, and what the robot's own actions predict in their place."""

from __future__ import annotations

from ialp.augment import AugmentConfig, Augmenter
from ialp.augment.predicates import PerceptPredicate, PredicateContext
from ialp.facts import Fact
from ialp.llm.scripted import ScriptedBackend
from ialp.observation import Observation, SkillResult
from ialp.pddl import parse_action
from ialp.pddl.logic import Atom
from ialp.pddl.model import State
from ialp.tasks import get_task

AT_BOX = Atom("at", ("pill_box",))
UNSEEN = {"reason": "not in the map", "observed": False}


def _obs(*percepts: Fact) -> Observation:
    task = get_task("take_pillbox")
    return Observation(step=1, objects=task.objects, percepts=percepts)


def test_an_unseen_object_keeps_what_the_robots_move_predicts():
    obs = _obs(Fact(AT_BOX, False, "perception:map-distance", UNSEEN, 0.5))
    ctx = PredicateContext(predicted={AT_BOX: "(move drawer)"})
    f = PerceptPredicate("at").evaluate(obs, ("pill_box",), ctx)
    assert f.value and f.source == "belief"
    assert f.evidence["predicted_by"] == "(move drawer)"
    assert f.evidence["perception"]["source"] == "perception:map-distance"
    assert f.evidence["perception"]["observed"] is False


def test_without_a_prediction_the_percept_stands():
    obs = _obs(Fact(AT_BOX, False, "perception:map-distance", UNSEEN, 0.5))
    f = PerceptPredicate("at").evaluate(obs, ("pill_box",), PredicateContext())
    assert not f.value and f.source == "perception:map-distance"


def test_a_percept_that_looked_overrules_the_prediction():
    looked = {"distance_m": 2.4}
    obs = _obs(Fact(AT_BOX, False, "perception:map-distance", looked))
    ctx = PredicateContext(predicted={AT_BOX: "(move drawer)"})
    f = PerceptPredicate("at").evaluate(obs, ("pill_box",), ctx)
    assert not f.value and f.source == "perception:map-distance"


def _augmenter() -> tuple[Augmenter, object]:
    task = get_task("take_pillbox")
    aug = Augmenter(ScriptedBackend(), task.domain, AugmentConfig())
    aug.ep.objects = task.objects
    return aug, task


def test_update_predicts_the_grounding_atoms_of_a_successful_action():
    aug, task = _augmenter()
    move = parse_action("(move drawer)", task.domain, task.objects)
    before = State.of([Atom("find", ("drawer",)), Atom("in", ("pill_box", "drawer"))])
    aug.update(move, SkillResult(move, True), before)
    assert aug.ep.predicted == {Atom("at", ("drawer",)): "(move drawer)", AT_BOX: "(move drawer)"}
    # scanning the drawer keeps the prediction about the box, made by the move
    scan = parse_action("(scan drawer)", task.domain, task.objects)
    after_move = State.of([*before.atoms, Atom("at", ("drawer",)), AT_BOX])
    aug.update(scan, SkillResult(scan, True), after_move)
    assert aug.ep.predicted[AT_BOX] == "(move drawer)"
    assert aug.ep.predicted[Atom("detected", ("drawer",))] == "(scan drawer)"


def test_a_failed_action_withdraws_the_predictions_about_its_arguments():
    aug, task = _augmenter()
    aug.ep.predicted = {AT_BOX: "(move drawer)", Atom("at", ("drawer",)): "(move drawer)"}
    scan = parse_action("(scan pill_box)", task.domain, task.objects)
    aug.update(scan, SkillResult(scan, False, failure="not_seen"), State.of([AT_BOX]))
    assert aug.ep.predicted == {Atom("at", ("drawer",)): "(move drawer)"}
