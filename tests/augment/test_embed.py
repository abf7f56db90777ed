"""Object matching: normalisation, exact/alias/embedding steps, thresholds, embedders."""

from __future__ import annotations

import numpy as np
import pytest
from augment_fixtures import minilm  # noqa: F401  (fixture)

from ialp.augment.embed import (
    EMBEDDERS,
    ExactEmbedder,
    LexicalEmbedder,
    MiniLMEmbedder,
    TextEmbedder,
    default_embedder,
    make_embedder,
    normalise_name,
)
from ialp.augment.matching import DEFAULT_THRESHOLD, ObjectMatcher, task_objects
from ialp.errors import ConfigError, UnknownNameError
from ialp.pddl.model import TypedObject
from ialp.tasks import get_task

OBJECTS = get_task("take_pillbox").objects


def by_name(name: str) -> TypedObject:
    return next(o for o in OBJECTS if o.name == name)


class KeywordEmbedder:
    """A user-supplied embedder: one axis per keyword (shows the protocol is pluggable)."""

    name = "keywords"
    KEYWORDS = ("table", "box", "person", "hanger")

    def embed(self, texts):
        out = np.zeros((len(texts), len(self.KEYWORDS) + 1), dtype=np.float32)
        for i, t in enumerate(texts):
            for j, k in enumerate(self.KEYWORDS):
                out[i, j] = float(k in t)
            out[i, -1] = 0.01
            out[i] /= np.linalg.norm(out[i])
        return out


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("The Cloth_Hanger ", "cloth hanger"),
        ("pill-box", "pill box"),
        ("black_table", "black table"),
        ("  me ", "me"),
        ("a  red   cup", "red cup"),
        ("", ""),
    ],
)
def test_normalise_name(text, expected):
    assert normalise_name(text) == expected


def test_exact_name_matches_with_score_one_without_embedding():
    matcher = ObjectMatcher(ExactEmbedder())
    [m] = matcher.match(["Pill Box"], OBJECTS)
    assert m.object == by_name("pill_box")
    assert (m.score, m.method) == (1.0, "exact")
    assert m.matched and m.reason is None


def test_exact_embedder_matches_nothing_else():
    matcher = ObjectMatcher(ExactEmbedder())
    matches = matcher.match(["cloth_hanger", "pillbox", "black_table"], OBJECTS)
    assert [m.object.name if m.object else None for m in matches] == [None, None, "black_table"]
    assert matches[0].score == 0.0
    assert "threshold" in matches[0].reason and matches[0].best is not None


def test_lexical_embedder_catches_spelling_not_synonyms():
    matcher = ObjectMatcher(LexicalEmbedder())
    spelled, synonym = matcher.match(["pillbox", "cloth hanger"], OBJECTS)
    assert spelled.object == by_name("pill_box") and spelled.method == "embedding"
    assert spelled.embedder == "lexical"
    assert synonym.object is None  # "cloth hanger" shares no letters' worth with coat_stand
    assert synonym.best_score < DEFAULT_THRESHOLD


def test_pronoun_alias_step_is_recorded_and_can_be_turned_off():
    matcher = ObjectMatcher(ExactEmbedder())
    [me] = matcher.match(["me"], OBJECTS)
    assert me.object == by_name("user")
    assert me.method == "alias" and me.text == "the user"
    [plain] = ObjectMatcher(ExactEmbedder(), aliases={}).match(["me"], OBJECTS)
    assert plain.object is None and plain.method == "embedding"


def test_below_threshold_is_no_match_with_best_and_runner_up_kept():
    matcher = ObjectMatcher(LexicalEmbedder(), threshold=0.99)
    [m] = matcher.match(["small table"], OBJECTS)
    assert m.object is None
    assert m.best is not None and m.best.name.endswith("_table")
    assert m.runner_up is not None and m.runner_up.name.endswith("_table")
    assert m.best_score == m.score >= m.runner_up_score
    assert m.reason.startswith("no object is similar enough")
    [loose] = ObjectMatcher(LexicalEmbedder(), threshold=0.3).match(["small table"], OBJECTS)
    assert loose.object == m.best and loose.reason is None


def test_custom_embedder_satisfies_protocol_and_is_used():
    emb = KeywordEmbedder()
    assert isinstance(emb, TextEmbedder)
    [m] = ObjectMatcher(emb, threshold=0.5).match(["cardboard box"], OBJECTS)
    assert m.embedder == "keywords"
    assert m.object is not None and m.object.name in ("paper_box", "pill_box")
    assert m.runner_up is not None and m.runner_up.name in ("paper_box", "pill_box")


def test_empty_names_and_empty_world_are_recorded():
    matcher = ObjectMatcher(ExactEmbedder())
    [empty] = matcher.match(["  "], OBJECTS)
    assert empty.object is None and empty.reason == "empty name"
    [lonely] = matcher.match(["book"], [])
    assert lonely.object is None and lonely.reason == "the world reports no objects"


def test_task_objects_deduplicates_in_order():
    matcher = ObjectMatcher(ExactEmbedder())
    matches = matcher.match(["pill_box", "drawer", "pill box", "nothing", "me"], OBJECTS)
    assert task_objects(matches) == (by_name("pill_box"), by_name("drawer"), by_name("user"))


def test_to_dict_is_json_ready():
    [m] = ObjectMatcher(ExactEmbedder()).match(["drawer"], OBJECTS)
    d = m.to_dict()
    assert d["object"] == "drawer" and d["method"] == "exact" and d["score"] == 1.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"threshold": 2.0}, "threshold"),
        ({"embedder": object()}, "embedder"),
    ],
)
def test_matcher_rejects_bad_configuration(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        ObjectMatcher(**kwargs)


def test_match_rejects_bad_inputs():
    matcher = ObjectMatcher(ExactEmbedder())
    with pytest.raises(ConfigError, match="not one string"):
        matcher.match("book", OBJECTS)
    with pytest.raises(ConfigError, match="TypedObject"):
        matcher.match(["book"], ["book"])


def test_embedder_registry_and_did_you_mean():
    assert set(EMBEDDERS.names()) == {"exact", "lexical", "minilm"}
    assert isinstance(make_embedder("lexical"), LexicalEmbedder)
    assert isinstance(default_embedder("exact"), ExactEmbedder)
    assert isinstance(default_embedder(), MiniLMEmbedder)  # not loaded until used
    with pytest.raises(UnknownNameError, match="did you mean 'minilm'"):
        make_embedder("minilmm")


def test_lexical_vectors_are_normalised_and_deterministic():
    emb = LexicalEmbedder()
    a = emb.embed(["coat stand", "coat stand", "drawer"])
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0)
    assert np.array_equal(a[0], a[1]) and not np.array_equal(a[0], a[2])
    with pytest.raises(ConfigError, match="not one string"):
        emb.embed("drawer")


def test_minilm_rejects_a_missing_model_directory(tmp_path):
    with pytest.raises(ConfigError, match="not a directory"):
        MiniLMEmbedder(str(tmp_path / "nope"))


# -- integration: the real all-MiniLM-L6-v2 --------------------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize(
    ("query", "expected"),
    [
        ("cloth hanger", "coat_stand"),
        ("cloth_hanger", "coat_stand"),
        ("pill box", "pill_box"),
        ("pillbox", "pill_box"),
        ("black table", "black_table"),
        ("me", "user"),
        ("bookshelf", "bookshelf"),
        ("blue bucket", "blue_bucket"),
    ],
)
def test_minilm_matches_the_task_objects(minilm, query, expected):  # noqa: F811
    [m] = minilm.match([query], OBJECTS)
    assert m.object is not None, m.reason
    assert m.object.name == expected
    assert m.runner_up_score is None or m.score >= m.runner_up_score


@pytest.mark.integration
def test_minilm_rejects_unrelated_names(minilm):  # noqa: F811
    matches = minilm.match(["banana", "kitchen sink"], OBJECTS)
    assert [m.object for m in matches] == [None, None]
    assert all(m.best_score < DEFAULT_THRESHOLD for m in matches)


@pytest.mark.integration
def test_minilm_alone_is_not_sure_about_me_which_is_why_the_alias_exists(minilm):  # noqa: F811
    plain = ObjectMatcher(minilm.embedder, aliases={})
    [me] = plain.match(["me"], OBJECTS)
    assert me.best == by_name("user")  # ranked first, but ...
    assert me.best_score < DEFAULT_THRESHOLD  # ... too weakly for the threshold
    [aliased] = minilm.match(["me"], OBJECTS)
    assert aliased.method == "alias" and aliased.score > DEFAULT_THRESHOLD + 0.2


@pytest.mark.integration
def test_minilm_model_is_loaded_once_per_process(minilm):  # noqa: F811
    other = MiniLMEmbedder()
    assert other._model() is minilm.embedder._model()
    v = other.embed(["coat stand"])
    assert v.shape == (1, 384)
    assert np.isclose(float(np.linalg.norm(v)), 1.0, atol=1e-5)
