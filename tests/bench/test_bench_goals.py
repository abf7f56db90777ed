from __future__ import annotations

import pytest

from ialp.bench.goals import load_goal_items, markdown_table, run_goal_bench, write_goal_bench
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm.scripted import ScriptedBackend

EXTRACTION = (
    '{"object_name": "book", "related_object_name": "black_table", '
    '"other_object_names": ["bookshelf"]}'
)
ITEMS = """scene = "take_pillbox"
[[item]]
split = "dev"
instruction = "Put the book on the bookshelf."
goal = "(on book bookshelf)"
[[item]]
split = "held-out"
instruction = "Pick up the book."
goal = "(holding book)"
"""


def test_the_built_in_items_load_and_are_split():
    scene, items = load_goal_items()
    assert scene.name == "take_pillbox" and len(items) >= 30
    assert {i.split for i in items} == {"dev", "held-out"}
    # alerts are items without a goal; the held-out sets have goals outside the templates
    assert any(i.goal is None and i.kind == "missing" for i in items if i.split == "held-out")
    assert sum(i.outside_templates for i in items if i.split != "dev") >= 10
    # the five tasks' own instructions are among the dev items
    from ialp.tasks import iter_tasks

    dev = {i.instruction for i in items if i.split == "dev"}
    assert {t.instruction for t in iter_tasks()} <= dev


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (('split = "dev"', 'split = "train"'), "split 'train'"),
        (("(holding book)", "(in pill_box drawer)"), "already holds"),
        (("(holding book)", "(holding bok)"), "item 2: goal"),
        (('instruction = "Pick up the book."', 'instruction = ""'), "non-empty"),
    ],
)
def test_bad_items_are_refused_with_the_item_and_reason(tmp_path, edit, match):
    p = tmp_path / "items.toml"
    p.write_text(ITEMS.replace(*edit))
    with pytest.raises(ConfigError, match=match):
        load_goal_items(p)


def test_bench_runs_every_method_and_writes_the_table(tmp_path):
    p = tmp_path / "items.toml"
    p.write_text(ITEMS)
    be = ScriptedBackend(lambda prompt, n: [EXTRACTION] * n)
    outcomes = run_goal_bench(be, methods=["score", "score-pmi"], items_path=p)
    assert [(o.method, o.split) for o in outcomes] == [
        ("score", "dev"), ("score", "held-out"), ("score-pmi", "dev"), ("score-pmi", "held-out"),
    ]  # fmt: skip
    assert all(o.goal for o in outcomes) and all(o.llm_calls >= 2 for o in outcomes)
    table = markdown_table(outcomes, model="scripted:script")
    assert "| score-pmi |" in table and "/1 " in table
    paths = write_goal_bench(outcomes, tmp_path / "out", model="m")
    assert len(paths["outcomes"].read_text().splitlines()) == 4
    with pytest.raises(UnknownNameError):
        run_goal_bench(be, methods=["pmi"], items_path=p)


def test_missing_items_need_no_goal_and_relations_must_hold(tmp_path):
    p = tmp_path / "items.toml"
    p.write_text(
        ITEMS + '[[item]]\nsplit = "dev"\nkind = "missing"\ninstruction = "Bring the banana."\n'
        'missing = "banana"\n'
    )
    _, items = load_goal_items(p)
    assert items[-1].goal is None and items[-1].missing == "banana"
    p.write_text(
        ITEMS.replace(
            'goal = "(on book bookshelf)"',
            'goal = "(on book bookshelf)"\nrelations = ["(on book wooden_table)"]',
        )
    )
    with pytest.raises(ConfigError, match="not so in the scene"):
        load_goal_items(p)
    p.write_text(ITEMS.replace('split = "dev"', 'split = "dev"\nkind = "odd"'))
    with pytest.raises(UnknownNameError, match="kind"):
        load_goal_items(p)


def test_items_can_change_the_scene_to_ask_for_closing_or_letting_go(tmp_path):
    p = tmp_path / "items.toml"
    p.write_text(
        ITEMS + '[[item]]\nsplit = "dev"\ninstruction = "Close the drawer."\n'
        'init_add = ["(opened drawer)"]\ngoal = "(not (opened drawer))"\n'
    )
    scene, items = load_goal_items(p)
    closing = items[-1]
    assert "(opened drawer)" not in {str(a) for a in scene.init.atoms}
    assert "(opened drawer)" in {str(a) for a in closing.init.atoms}
    p.write_text(
        ITEMS.replace(
            'goal = "(holding book)"', 'init_add = ["(holdin book)"]\ngoal = "(holding book)"'
        )
    )
    with pytest.raises(ConfigError, match="init_add"):
        load_goal_items(p)
    p.write_text(ITEMS.replace('goal = "(holding book)"', 'goal = "(holding book)"\ninit = []'))
    with pytest.raises(ConfigError, match="unknown field"):
        load_goal_items(p)


def test_goals_are_judged_by_meaning_not_by_atoms(tmp_path):
    """A goal with the gold goal's atoms but another meaning is wrong."""
    from ialp.pddl.logic import equivalent
    from ialp.pddl.text import parse_goal

    scene, _ = load_goal_items()

    def g(text):
        return parse_goal(text, scene.domain, scene.objects)

    assert not equivalent(g("(not (on book bookshelf))"), g("(on book bookshelf)"))
    assert equivalent(g("(and (at user) (holding book))"), g("(and (holding book) (at user))"))
    assert not equivalent(g("(holding book)"), g("(and (holding book) (at user))"))


def test_stored_goals_are_judged_again_in_the_states_the_task_can_be_in(tmp_path):
    """A thing has one support, so "on the white table" means "moved from the black table to
    the white one"; --rescore rejudges a stored run without a model."""
    from ialp.bench.goals import GoalOutcome, judge, rescore_goal_bench

    p = tmp_path / "items.toml"
    moved = "(and (on book white_table) (not (on book black_table)))"
    p.write_text(ITEMS.replace('goal = "(on book bookshelf)"', f'goal = "{moved}"'))
    _, items = load_goal_items(p)
    assert str(items[0].core) == "(on book white_table)" and not items[0].outside_templates

    def g(text):
        from ialp.pddl.text import parse_goal

        scene, _ = load_goal_items(p)
        return parse_goal(text, scene.domain, scene.objects)

    assert judge(g("(on book white_table)"), items[0]) == (True, False)
    assert judge(g(moved), items[0]) == (True, True)
    assert judge(g("(not (on book black_table))"), items[0]) == (False, False)
    old = GoalOutcome(
        "read", "dev", items[0].instruction, moved, "(on book white_table)", False, 1, 0.1
    )
    write_goal_bench([old], tmp_path / "run" / "m", model="m")
    ((model, outcomes, _),) = rescore_goal_bench(tmp_path / "run", items_path=p).values()
    assert model == "m" and outcomes[0].correct and not outcomes[0].correct_strict
    assert "dev 0/1" in (tmp_path / "run" / "m" / "goals.md").read_text()  # strict line
    lost = GoalOutcome("read", "dev", "Fetch the moon.", moved, None, False, 1, 0.1)
    write_goal_bench([lost], tmp_path / "run" / "m", model="m")
    with pytest.raises(ConfigError, match=r"no item has the instruction 'Fetch the moon\.'"):
        rescore_goal_bench(tmp_path / "run", items_path=p)


def test_the_reader_alone_runs_without_a_model_and_counts_per_file(tmp_path):
    from ialp.bench.goals import READER_ALONE, by_file_table, run_reader_bench

    path = tmp_path / "items.toml"
    path.write_text(
        ITEMS
        + '[[item]]\nsplit = "dev"\nkind = "missing"\ninstruction = "Water the plant."\n'
        + 'missing = "plant"\n',
        encoding="utf-8",
    )
    outcomes = run_reader_bench(items_path=path)
    assert [o.method for o in outcomes] == [READER_ALONE] * 3
    assert all(o.llm_calls == 0 and o.source == "items.toml" for o in outcomes)
    assert [o.correct for o in outcomes] == [True, True, True]
    assert outcomes[2].alerted and "plant" in outcomes[2].error
    table = by_file_table(outcomes)
    assert "| read-alone | items.toml | 3/3" in table
    held = run_reader_bench(items_path=path, splits=["held-out"])
    assert [o.instruction for o in held] == ["Pick up the book."]
