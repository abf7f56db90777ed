"""The room domain, action by action: preconditions (with the exact unmet list) and effects.

States are built from the place_box task's initial state (every object of the paper's room,
nothing detected, the robot near nothing) by adding and removing atoms by hand, so that each
test shows one precondition or one effect.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ialp.errors import ActionError, IalpError
from ialp.pddl import (
    Atom,
    GroundAction,
    Semantics,
    State,
    TypedObject,
    holds,
    parse_action,
    to_pddl,
)

ACTIONS = {
    "move": ("locatable",),
    "scan": ("locatable",),
    "grasp": ("item",),
    "place": ("portable", "surface"),
    "insert": ("portable", "shelf"),
    "lift": ("heavy", "surface"),
    "pull": ("sliding",),
    "rotate": ("hinged",),
    "push": ("openable",),
    "reach": ("locatable",),
    "adjust": ("locatable",),
    "alert": (),
    "stop": (),
}
ITEMS = ("blue_bucket", "blue_jacket", "book", "paper_box", "pill_box")


def atom(text: str) -> Atom:
    """``"(on a b)"`` -> ``Atom("on", ("a", "b"))`` without going through ialp's parsers."""
    name, *args = text.strip().strip("()").split()
    return Atom(name, tuple(args))


def A(name: str, *args: str) -> GroundAction:
    return GroundAction(name, tuple(args))


def with_(state: State, *add: str, remove: tuple[str, ...] = ()) -> State:
    return state.with_changes(add=[atom(a) for a in add], delete=[atom(r) for r in remove])


def delta(before: State, after: State) -> tuple[set[str], set[str]]:
    """(added, removed) as PDDL text."""
    return (
        {str(a) for a in after.atoms - before.atoms},
        {str(a) for a in before.atoms - after.atoms},
    )


def run(sem: Semantics, state: State, *actions: GroundAction) -> State:
    for a in actions:
        state = sem.apply(state, a)
    return state


def unmet_text(sem: Semantics, state: State, action: GroundAction) -> list[str]:
    return [to_pddl(f) for f in sem.check(state, action).unmet]


# --- the domain as a whole --------------------------------------------------------------------


def test_the_domain_has_the_thirteen_actions_with_their_parameter_types(room):
    assert set(room.actions) == set(ACTIONS)
    for name, types in ACTIONS.items():
        assert tuple(p.type for p in room.actions[name].params) == types, name


def test_only_perception_predicates_are_static(room):
    # find, graspable and placeable describe what perception will report; no action changes them
    assert room.static_predicates == {"find", "graspable", "placeable"}


def test_initially_only_moves_to_found_objects_and_alert_stop_are_applicable(sem, init):
    found = sorted(a.args[0] for a in init.atoms if a.predicate == "find")
    assert "pill_box" not in found  # hidden in the closed drawer
    expected = {A("move", o) for o in found} | {A("alert"), A("stop")}
    assert set(sem.applicable_actions(init)) == expected
    # alert and stop change nothing, so they are not successors
    assert {a for a, _ in sem.successors(init)} == {A("move", o) for o in found}


def test_apply_refuses_an_inapplicable_action_and_says_why(sem, init):
    with pytest.raises(ActionError) as e:
        sem.apply(init, A("grasp", "paper_box"))
    assert isinstance(e.value, IalpError)
    msg = str(e.value)
    assert "(grasp paper_box) is not executable" in msg
    assert "(at paper_box) is false" in msg
    assert "(detected paper_box) is false" in msg
    # check=False applies the effects anyway
    s = sem.apply(init, A("grasp", "paper_box"), check=False)
    assert atom("(holding paper_box)") in s
    assert atom("(on paper_box wooden_table)") not in s


def test_check_reason_of_an_executable_action(sem, init):
    c = sem.check(init, A("move", "book"))
    assert c.ok and bool(c) and c.unmet == ()
    assert c.reason() == "(move book) is executable"


# --- move -------------------------------------------------------------------------------------


def test_move_needs_a_path(sem, init):
    assert unmet_text(sem, init, A("move", "pill_box")) == ["(find pill_box)"]
    s = with_(init, remove=("(find book)",))
    assert unmet_text(sem, s, A("move", "book")) == ["(find book)"]


def test_move_needs_the_robot_not_already_there(sem, init):
    s = with_(init, "(at wooden_table)")
    assert unmet_text(sem, s, A("move", "wooden_table")) == ["(not (at wooden_table))"]
    s = with_(init, "(at pill_box)")
    assert unmet_text(sem, s, A("move", "pill_box")) == ["(find pill_box)", "(not (at pill_box))"]


def test_move_to_a_surface_brings_the_robot_near_what_is_on_it(sem, init):
    added, removed = delta(init, sem.apply(init, A("move", "wooden_table")))
    assert added == {"(at wooden_table)", "(at paper_box)"}
    assert removed == set()


def test_move_to_an_object_brings_the_robot_near_its_support(sem, init):
    added, removed = delta(init, sem.apply(init, A("move", "book")))
    assert added == {"(at book)", "(at black_table)"}
    assert removed == set()


def test_move_to_a_container_brings_the_robot_near_its_content(sem, init):
    added, removed = delta(init, sem.apply(init, A("move", "drawer")))
    assert added == {"(at drawer)", "(at pill_box)"}
    assert removed == set()


def test_move_to_a_contained_object_brings_the_robot_near_its_container(sem, init):
    s = with_(init, "(find pill_box)")
    added, _ = delta(s, sem.apply(s, A("move", "pill_box")))
    assert added == {"(at pill_box)", "(at drawer)"}


def test_move_never_detects(sem, init):
    for a, nxt in sem.successors(init):
        assert a.name == "move"
        assert not any(x.predicate == "detected" for x in nxt.atoms - init.atoms), a


def test_move_leaves_what_is_behind_undetected_and_far(sem, init):
    s = run(sem, init, A("move", "wooden_table"), A("scan", "wooden_table"), A("scan", "paper_box"))
    assert {"(detected wooden_table)", "(detected paper_box)"} <= {str(a) for a in s.atoms}
    added, removed = delta(s, sem.apply(s, A("move", "black_table")))
    assert added == {"(at black_table)", "(at book)"}  # the book is near, but not yet seen
    assert removed == {
        "(at wooden_table)",
        "(at paper_box)",
        "(detected wooden_table)",
        "(detected paper_box)",
    }


def test_move_keeps_the_held_object_with_the_robot(sem, init):
    s = run(sem, init, A("move", "paper_box"), A("scan", "paper_box"), A("grasp", "paper_box"))
    assert atom("(on paper_box wooden_table)") not in s
    nxt = sem.apply(s, A("move", "black_table"))
    added, removed = delta(s, nxt)
    assert added == {"(at black_table)", "(at book)"}
    assert removed == {"(at wooden_table)"}
    assert {atom("(at paper_box)"), atom("(detected paper_box)"), atom("(holding paper_box)")} <= (
        nxt.atoms
    )


def test_move_keeps_co_located_detections(sem, init):
    # near the table and the book on it, both seen; moving "to the book" keeps both
    s = run(sem, init, A("move", "black_table"), A("scan", "black_table"))
    s = with_(s, remove=("(at book)",))  # pretend the robot is not near the book yet
    added, removed = delta(s, sem.apply(s, A("move", "book")))
    assert added == {"(at book)"}
    assert removed == set()


def test_the_robot_is_near_one_place_at_a_time(sem, init):
    s = init
    for target in ("coat_stand", "door", "user", "blue_bucket", "drawer", "book"):
        s = sem.apply(s, A("move", target))
        near = {a.args[0] for a in s.atoms if a.predicate == "at"}
        related = {
            x for a in s.atoms if a.predicate in ("on", "in") and target in a.args for x in a.args
        }
        assert near == {target} | related, target


# --- scan -------------------------------------------------------------------------------------


def test_scan_detects_what_the_robot_is_near(sem, init):
    s = sem.apply(init, A("move", "paper_box"))
    added, removed = delta(s, sem.apply(s, A("scan", "paper_box")))
    assert (added, removed) == ({"(detected paper_box)"}, set())
    # the support is near too and can be scanned as well
    assert sem.check(s, A("scan", "wooden_table")).ok


def test_scan_needs_the_robot_near(sem, init):
    assert unmet_text(sem, init, A("scan", "paper_box")) == ["(at paper_box)"]


def test_scan_only_what_is_not_detected_yet(sem, init):
    s = run(sem, init, A("move", "paper_box"), A("scan", "paper_box"))
    assert unmet_text(sem, s, A("scan", "paper_box")) == ["(not (detected paper_box))"]


def test_scan_is_blocked_for_an_item_in_a_closed_drawer(sem, init):
    s = sem.apply(init, A("move", "drawer"))
    assert atom("(at pill_box)") in s
    assert unmet_text(sem, s, A("scan", "pill_box")) == [
        "(or (not (in pill_box drawer)) (opened drawer))"
    ]
    assert sem.check(s, A("scan", "pill_box")).reason() == (
        "(scan pill_box) is not executable: "
        "(or (not (in pill_box drawer)) (opened drawer)) does not hold"
    )
    assert sem.check(s, A("scan", "drawer")).ok  # the drawer itself is visible
    s = run(sem, s, A("scan", "drawer"), A("pull", "drawer"))
    assert sem.check(s, A("scan", "pill_box")).ok
    # closing the drawer again hides the pill box from a new scan
    s = sem.apply(s, A("push", "drawer"))
    assert not sem.check(s, A("scan", "pill_box")).ok


def test_scan_is_not_blocked_by_a_shelf_or_a_hinged_object(sem, init):
    s = with_(init, "(in book bookshelf)", "(in paper_box door)", "(at book)", "(at paper_box)")
    assert sem.check(s, A("scan", "book")).ok
    assert sem.check(s, A("scan", "paper_box")).ok


# --- grasp ------------------------------------------------------------------------------------


def test_grasp_lists_exactly_the_unmet_preconditions(sem, init):
    assert unmet_text(sem, State(), A("grasp", "paper_box")) == [
        "(at paper_box)",
        "(detected paper_box)",
        "(graspable paper_box)",
        "(reachable paper_box)",
    ]
    assert unmet_text(sem, init, A("grasp", "paper_box")) == [
        "(at paper_box)",
        "(detected paper_box)",
    ]
    ready = run(sem, init, A("move", "paper_box"), A("scan", "paper_box"))
    assert sem.check(ready, A("grasp", "paper_box")).ok
    s = with_(ready, remove=("(graspable paper_box)", "(reachable paper_box)"))
    assert unmet_text(sem, s, A("grasp", "paper_box")) == [
        "(graspable paper_box)",
        "(reachable paper_box)",
    ]


def test_grasp_needs_a_free_hand(sem, init):
    ready = run(sem, init, A("move", "paper_box"), A("scan", "paper_box"))
    for held in ITEMS:
        s = with_(ready, f"(holding {held})")
        assert unmet_text(sem, s, A("grasp", "paper_box")) == [f"(not (holding {held}))"]
    s = with_(ready, "(holding book)", "(holding pill_box)")
    assert unmet_text(sem, s, A("grasp", "paper_box")) == [
        "(not (holding book))",
        "(not (holding pill_box))",
    ]
    # holding a non-item (nothing can grasp one, but the state may say so) does not block
    assert sem.check(with_(ready, "(holding drawer)"), A("grasp", "paper_box")).ok


def test_grasp_unreachable_bucket_in_the_lift_task(sem, tasks):
    t = tasks["lift_bucket"]
    s = run(sem, t.init, A("move", "blue_bucket"), A("scan", "blue_bucket"))
    assert unmet_text(sem, s, A("grasp", "blue_bucket")) == ["(reachable blue_bucket)"]
    c = sem.check(s, A("grasp", "blue_bucket"))
    assert c.reason() == ("(grasp blue_bucket) is not executable: (reachable blue_bucket) is false")


def test_grasp_takes_the_object_off_its_support(sem, init):
    ready = run(sem, init, A("move", "paper_box"), A("scan", "paper_box"))
    added, removed = delta(ready, sem.apply(ready, A("grasp", "paper_box")))
    assert added == {"(holding paper_box)"}
    assert removed == {"(on paper_box wooden_table)"}  # at/detected unchanged


def test_grasp_takes_the_object_out_of_its_container(sem, init):
    s = run(
        sem,
        init,
        A("move", "drawer"),
        A("scan", "drawer"),
        A("pull", "drawer"),
        A("scan", "pill_box"),
    )
    added, removed = delta(s, sem.apply(s, A("grasp", "pill_box")))
    assert added == {"(holding pill_box)"}
    assert removed == {"(in pill_box drawer)"}


def test_grasp_clears_every_on_and_in_of_the_object(sem, init):
    s = with_(
        init,
        "(at book)",
        "(detected book)",
        "(reachable book)",
        "(on book white_table)",
        "(in book bookshelf)",
        "(on paper_box book)",
    )
    nxt = sem.apply(s, A("grasp", "book"))
    assert not any(a.predicate in ("on", "in") and a.args[0] == "book" for a in nxt.atoms)
    assert atom("(on paper_box book)") in nxt  # what is on the book is not the book's support


@pytest.mark.parametrize("thing", ["drawer", "door", "black_table", "user", "bookshelf"])
def test_grasp_only_items(sem, init, room, objects, thing):
    with pytest.raises(ActionError, match=r"must be a item"):
        sem.check(init, A("grasp", thing))
    with pytest.raises(ActionError, match=rf"grasp: {thing} is a \w+, but \?obj must be a item"):
        parse_action(f"(grasp {thing})", room, objects)


def test_grasp_a_heavy_object_is_a_ground_action(sem):
    assert A("grasp", "blue_bucket") in sem.ground_actions


# --- place / insert / lift --------------------------------------------------------------------


def holding_near(sem: Semantics, init: State, obj: str, target: str) -> State:
    """The robot holds ``obj`` and is near ``target``, which it has seen."""
    s = with_(init, f"(holding {obj})", f"(at {obj})", f"(detected {obj})", f"(reachable {obj})")
    s = with_(
        s, remove=tuple(str(a) for a in s.atoms if a.predicate in ("on", "in") and a.args[0] == obj)
    )
    return run(sem, s, A("move", target), A("scan", target))


def test_place_puts_the_held_object_on_a_surface(sem, init):
    s = holding_near(sem, init, "paper_box", "black_table")
    added, removed = delta(s, sem.apply(s, A("place", "paper_box", "black_table")))
    assert added == {"(on paper_box black_table)"}
    assert removed == {"(holding paper_box)"}


def test_place_preconditions(sem, init):
    s = holding_near(sem, init, "paper_box", "black_table")
    for missing in ("at black_table", "holding paper_box", "detected black_table"):
        bad = with_(s, remove=(f"({missing})",))
        assert unmet_text(sem, bad, A("place", "paper_box", "black_table")) == [f"({missing})"]
    bad = with_(s, remove=("(reachable black_table)",))
    assert unmet_text(sem, bad, A("place", "paper_box", "black_table")) == [
        "(reachable black_table)"
    ]
    # the floor is a surface but nothing was found placeable on it
    s = with_(init, "(holding paper_box)", "(at floor)", "(detected floor)", "(reachable floor)")
    assert unmet_text(sem, s, A("place", "paper_box", "floor")) == ["(placeable floor)"]


def test_a_heavy_object_cannot_be_placed(sem, init, room, objects):
    s = holding_near(sem, init, "blue_bucket", "white_table")
    with pytest.raises(ActionError, match=r"blue_bucket is a heavy, but \?obj must be a portable"):
        sem.check(s, A("place", "blue_bucket", "white_table"))
    with pytest.raises(ActionError, match=r"must be a portable"):
        sem.apply(s, A("place", "blue_bucket", "white_table"))
    with pytest.raises(ActionError, match=r"must be a portable \(e\.g\. blue_jacket, book"):
        parse_action("place(blue_bucket, white_table)", room, objects)
    assert not any(a.name == "place" and "blue_bucket" in a.args for a in sem.ground_actions)
    # it is lifted instead
    assert sem.check(s, A("lift", "blue_bucket", "white_table")).ok


@pytest.mark.parametrize(
    ("action", "message"),
    [
        (("place", "book", "bookshelf"), r"bookshelf is a shelf, but \?pla must be a surface"),
        (("place", "book", "coat_stand"), r"coat_stand is a hanger, but \?pla must be a surface"),
        (("insert", "book", "black_table"), r"black_table is a surface, but \?pla must be a shelf"),
        (("insert", "blue_bucket", "bookshelf"), r"blue_bucket is a heavy, but \?obj must be a"),
        (("lift", "book", "white_table"), r"book is a portable, but \?obj must be a heavy"),
        (("lift", "blue_bucket", "bookshelf"), r"bookshelf is a shelf, but \?pla must be a"),
        (("pull", "door"), r"door is a hinged, but \?obj must be a sliding"),
        (("rotate", "drawer"), r"drawer is a sliding, but \?obj must be a hinged"),
        (("push", "paper_box"), r"paper_box is a portable, but \?obj must be a openable"),
    ],
)
def test_typing_of_the_manipulation_actions(sem, init, room, objects, action, message):
    with pytest.raises(ActionError, match=message):
        sem.check(init, A(*action))
    with pytest.raises(ActionError, match=message):
        parse_action(f"({' '.join(action)})", room, objects)


def test_insert_slides_the_held_object_onto_the_shelf(sem, init):
    s = holding_near(sem, init, "book", "bookshelf")
    assert unmet_text(sem, s, A("insert", "book", "bookshelf")) == []
    added, removed = delta(s, sem.apply(s, A("insert", "book", "bookshelf")))
    assert added == {"(on book bookshelf)"}
    assert removed == {"(holding book)"}
    bad = with_(s, remove=("(placeable bookshelf)",))
    assert unmet_text(sem, bad, A("insert", "book", "bookshelf")) == ["(placeable bookshelf)"]
    bad = with_(s, remove=("(holding book)",))
    assert unmet_text(sem, bad, A("insert", "book", "bookshelf")) == ["(holding book)"]


def test_lift_sets_the_held_heavy_object_on_a_surface(sem, init):
    s = holding_near(sem, init, "blue_bucket", "white_table")
    added, removed = delta(s, sem.apply(s, A("lift", "blue_bucket", "white_table")))
    assert added == {"(on blue_bucket white_table)"}
    assert removed == {"(holding blue_bucket)"}
    bad = with_(s, remove=("(at white_table)", "(detected white_table)"))
    assert unmet_text(sem, bad, A("lift", "blue_bucket", "white_table")) == [
        "(at white_table)",
        "(detected white_table)",
    ]


# --- pull / rotate / push ---------------------------------------------------------------------


def near_seen(sem: Semantics, state: State, obj: str) -> State:
    return run(sem, state, A("move", obj), A("scan", obj))


def test_pull_opens_the_drawer(sem, init):
    s = near_seen(sem, init, "drawer")
    added, removed = delta(s, sem.apply(s, A("pull", "drawer")))
    assert (added, removed) == ({"(opened drawer)"}, set())


def test_pull_preconditions(sem, init):
    s = near_seen(sem, init, "drawer")
    assert unmet_text(sem, with_(s, "(opened drawer)"), A("pull", "drawer")) == [
        "(not (opened drawer))"
    ]
    assert unmet_text(sem, with_(s, "(holding book)"), A("pull", "drawer")) == [
        "(not (holding book))"
    ]
    bad = with_(s, remove=("(graspable drawer)", "(reachable drawer)"))
    assert unmet_text(sem, bad, A("pull", "drawer")) == [
        "(graspable drawer)",
        "(reachable drawer)",
    ]
    assert unmet_text(sem, init, A("pull", "drawer")) == ["(at drawer)", "(detected drawer)"]


def test_rotate_opens_the_door(sem, init):
    s = near_seen(sem, init, "door")
    added, removed = delta(s, sem.apply(s, A("rotate", "door")))
    assert (added, removed) == ({"(opened door)"}, set())
    assert unmet_text(sem, with_(s, "(opened door)"), A("rotate", "door")) == [
        "(not (opened door))"
    ]
    assert unmet_text(sem, with_(s, "(holding paper_box)"), A("rotate", "door")) == [
        "(not (holding paper_box))"
    ]
    bad = with_(s, remove=("(graspable door)",))
    assert unmet_text(sem, bad, A("rotate", "door")) == ["(graspable door)"]


@pytest.mark.parametrize("obj", ["drawer", "door"])
def test_push_closes_an_open_drawer_or_door(sem, init, obj):
    s = near_seen(sem, init, obj)
    assert unmet_text(sem, s, A("push", obj)) == [f"(opened {obj})"]
    s = with_(s, f"(opened {obj})")
    added, removed = delta(s, sem.apply(s, A("push", obj)))
    assert (added, removed) == (set(), {f"(opened {obj})"})
    # pushing needs no grasp and no free hand
    s2 = with_(s, "(holding book)", remove=(f"(graspable {obj})",))
    assert sem.check(s2, A("push", obj)).ok
    bad = with_(s, remove=(f"(reachable {obj})", f"(detected {obj})"))
    assert unmet_text(sem, bad, A("push", obj)) == [f"(detected {obj})", f"(reachable {obj})"]


def test_open_close_round_trip(sem, init):
    s = near_seen(sem, init, "door")
    assert run(sem, s, A("rotate", "door"), A("push", "door")) == s


# --- reach / adjust / alert / stop ------------------------------------------------------------


def test_reach_changes_nothing(sem, init):
    s = near_seen(sem, init, "user")
    assert sem.check(s, A("reach", "user")).ok
    assert sem.apply(s, A("reach", "user")) == s
    assert not sem.changes(s, A("reach", "user"))
    assert A("reach", "user") in sem.applicable_actions(s)
    assert A("reach", "user") not in {a for a, _ in sem.successors(s)}
    assert unmet_text(sem, init, A("reach", "user")) == ["(at user)", "(detected user)"]
    bad = with_(s, remove=("(reachable user)",))
    assert unmet_text(sem, bad, A("reach", "user")) == ["(reachable user)"]


def test_adjust_makes_a_detected_object_reachable(sem, tasks):
    s = near_seen(sem, tasks["lift_bucket"].init, "blue_bucket")
    added, removed = delta(s, sem.apply(s, A("adjust", "blue_bucket")))
    assert (added, removed) == ({"(reachable blue_bucket)"}, set())


def test_adjust_preconditions(sem, init, tasks):
    s = near_seen(sem, init, "paper_box")
    assert unmet_text(sem, s, A("adjust", "paper_box")) == ["(not (reachable paper_box))"]
    t = tasks["lift_bucket"].init
    assert unmet_text(sem, t, A("adjust", "blue_bucket")) == [
        "(at blue_bucket)",
        "(detected blue_bucket)",
    ]


@pytest.mark.parametrize("name", ["alert", "stop"])
def test_alert_and_stop_are_always_applicable_and_change_nothing(sem, init, name):
    for s in (State(), init, near_seen(sem, init, "drawer")):
        assert sem.check(s, A(name)).ok
        assert sem.apply(s, A(name)) == s
        assert not sem.changes(s, A(name))
        assert A(name) in sem.applicable_actions(s)
        assert A(name) not in {a for a, _ in sem.successors(s)}


# --- errors for actions that are not ground actions of the domain -----------------------------


def test_wrong_arity_and_unknown_object_raise_action_error(sem, init):
    with pytest.raises(ActionError, match=r"place takes 2 argument\(s\)"):
        sem.check(init, A("place", "book"))
    with pytest.raises(ActionError, match=r"unknown object 'boook'; did you mean 'book'"):
        sem.check(init, A("grasp", "boook"))


def test_unknown_action_name_raises_action_error(sem, init):
    with pytest.raises(ActionError, match=r"unknown action 'fly'"):
        sem.check(init, A("fly"))


def test_an_object_of_an_undeclared_type_is_a_clear_error(room):
    with pytest.raises(IalpError, match=r"unknown type 'nosuch'"):
        Semantics(room, [TypedObject("x", "nosuch")])


# --- properties over reachable states ---------------------------------------------------------


@st.composite
def walks(draw, tasks_by_name):
    """A task and a random walk of up to 12 state-changing steps from its initial state."""
    name = draw(st.sampled_from(sorted(tasks_by_name)))
    steps = draw(st.lists(st.integers(min_value=0, max_value=10_000), max_size=12))
    return name, steps


def test_properties_on_random_walks(sem, tasks):
    @settings(max_examples=150)
    @given(walks(tasks))
    def check(walk):
        name, steps = walk
        s = tasks[name].init
        for k in steps:
            succ = sem.successors(s)
            applicable = set(sem.applicable_actions(s))
            # applicable_actions agrees with check() on every ground action
            assert applicable == {a for a in sem.ground_actions if sem.check(s, a).ok}
            for a in sem.ground_actions:
                info = sem.info(a)
                assert info.test(s.atoms) == holds(info.precondition, s.atoms), a
            assert {a for a, _ in succ} <= applicable
            assert all(nxt != s for _, nxt in succ)
            if not succ:
                break
            a, nxt = succ[k % len(succ)]
            assert sem.apply(s, a) == nxt
            held = {x.args[0] for x in nxt.atoms if x.predicate == "holding"}
            assert len(held) <= 1  # one object at a time
            supported = {x.args[0] for x in nxt.atoms if x.predicate in ("on", "in")}
            assert not held & supported  # what is held rests on nothing
            if a.name == "move":
                to = a.args[0]
                near = {x.args[0] for x in nxt.atoms if x.predicate == "at"}
                related = {
                    y
                    for x in s.atoms
                    if x.predicate in ("on", "in") and to in x.args
                    for y in x.args
                }
                assert near == {to} | related | held
                seen = {x.args[0] for x in nxt.atoms if x.predicate == "detected"}
                assert seen <= near | {to}
            s = nxt

    check()
