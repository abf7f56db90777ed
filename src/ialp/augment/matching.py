"""Matching the object names an LLM extracts to the objects the world reports.

The LLM writes what the instruction says ("cloth_hanger", "pill_box", "me"); the world names
its objects its own way (``coat_stand``, ``pill_box``, ``user``). :class:`ObjectMatcher`
embeds both sides with a :class:`TextEmbedder` and keeps, for every query, the object with
the highest cosine similarity when it reaches a threshold; below it the query has no match,
and the :class:`ObjectMatch` says so (with the best candidate and its score).

The embedders are in :mod:`ialp.augment.embed`.

How a query is compared (in this order):

1. the query is normalised: lower case, ``_``/``-`` as spaces, a leading article dropped;
2. **exact**: a query equal to an object's name matches it with score 1.0;
   **clue** (step 0): a modifier that is no word of any name, before a head noun several
   objects share, picks the one whose modifier WordNet ties it to
   (:meth:`ialp.augment.lexicon.WordNet.clues`: "teak" is a *wood*, the wooden table;
   "alabaster" a *white*, "inky" "of the color of black ink"), when exactly one does; a
   last word WordNet lacks but that is two words it has is compared as those ("hatstand"
   as "hat stand");
3. **alias**: a pronoun for the person giving the instruction ("me", "myself", "us"...) is
   rewritten to ``the user`` (see :data:`PRONOUN_ALIASES`). all-MiniLM-L6-v2 ranks ``user``
   first for "me", but with a similarity of about 0.48, too close to unrelated objects
   (about 0.28) for a safe threshold; "the user" scores about 0.8;
4. **embedding**: each object is described twice, by its name ("coat stand") and by its name
   with its type ("coat stand (hanger)"); the object's score is the better of the two cosine
   similarities with the query. The type carries meaning the name lacks ("cloth hanger" is
   closest to "coat stand (hanger)", about 0.63, and to nothing else above 0.37).
5. **wordnet**: a query that matches nothing so far, or whose last word is only a modifier
   in the best object's name ("coat" and the *coat* stand: a coat is a garment), is looked up
   in WordNet
   (:mod:`ialp.augment.lexicon`; its head noun, the last word, in its first senses, or its
   last two words when WordNet knows them as one: "clothes tree"). Each
   synonym replaces the head ("the blue pail" -> "blue bucket") and is compared as in 4 (a
   synonym that is only a modifier of a name counts for nothing: "newspaper" -> "paper" is
   not the paper box; when the lookup finds nothing, the embedding's pick stays):
   it needs the threshold when it is a word of the object's name ("bucket"), and the
   threshold plus :data:`GLOSS_MARGIN` otherwise ("flora" is not the floor). A broader
   term that is the head noun of exactly one object's name replaces the head like a synonym
   ("anorak" -> *jacket*: the blue jacket is the only jacket; not for a compound of it,
   "notebook" -> *book*, which names a kind of its own). One that is the head noun of
   several ("carton" -> *box*, the head of "paper box" and "pill box") lets the concept's
   gloss ("a box made of cardboard") be compared instead: it must
   reach the threshold plus :data:`GLOSS_MARGIN`, and its best object must have that head
   noun ("desk" -> *table* fails: its gloss, "a piece of furniture with a writing surface
   ...", is closest to the drawer). A concept whose gloss calls it a covering of an object
   is that object: things stand on it as on what it covers ("lino": "a floor covering").
6. **narrower**: a query still unmatched whose head noun names a concept with a kind, one or
   two levels below it, that is a word of exactly one object's name is that object, when the
   query with that word as its head reaches the threshold ("my meds": *medication* -> *dose*
   -> *pill*, "my pill" scores 0.77 with the pill box). Everyday short forms WordNet lacks
   are read first as the word they shorten (:data:`ialp.augment.lexicon.INFORMAL`). Vague
   words ("thing", "stuff") are not looked up this way. A word WordNet lacks, or one none of
   whose words fits, stays unmatched.
7. **modifier**: a query of two words or more still unmatched whose modifier names, through
   its kinds (step 6), a modifier of exactly one object's name, and whose head noun is, in
   one of its senses, a kind of what that object's head noun first means, is that object
   when the query with the name's word reaches the threshold ("the med case": *medication*
   -> *pill*, and a case is a container, as a box is: "pill case", the pill box; "the
   medicine cabinet" fails, a cabinet being furniture); a modifier that is directly a kind of
   a name's modifier counts too ("the capsule case": a capsule is a *pill*);
8. **plural of a name's word**: a query still unmatched whose last word is a plural whose
   singular is a word of exactly one object's name is that object ("my heart pills": the
   pill box, as the embedding says of "pills" alone but not with "heart" before it).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.augment.embed import MiniLMEmbedder, TextEmbedder, normalise_name
from ialp.augment.lexicon import BASIC_COLOURS, COLOURS, WordNet, default_lexicon
from ialp.errors import ConfigError
from ialp.pddl.model import TypedObject

__all__ = [
    "DEFAULT_THRESHOLD",
    "GLOSS_MARGIN",
    "PRONOUN_ALIASES",
    "ObjectMatch",
    "ObjectMatcher",
    "task_objects",
]

#: Cosine similarity a match needs by default (all-MiniLM-L6-v2; see the module docstring).
DEFAULT_THRESHOLD = 0.5

#: How much more than the threshold a gloss needs to match (step 5 of the module docstring):
#: a gloss is a longer, looser text than a name.
GLOSS_MARGIN = 0.1

#: Pronouns for the person who gives the instruction, rewritten before embedding.
PRONOUN_ALIASES: Mapping[str, str] = {
    "me": "the user",
    "myself": "the user",
    "i": "the user",
    "us": "the user",
    "we": "the user",
    "ourselves": "the user",
}


@dataclass(frozen=True)
class ObjectMatch:
    """What one extracted name matched.

    ``object`` is ``None`` when no object reached the threshold (``reason`` says why; the best
    candidate is still in ``best``/``best_score``). ``runner_up`` is the second-best object
    and its score, to judge how clear the match was. ``method`` is ``exact``, ``alias`` (the
    query was rewritten to ``text`` first) or ``embedding``; ``embedder`` names the embedder.
    """

    query: str
    object: TypedObject | None
    score: float
    runner_up: TypedObject | None = None
    runner_up_score: float | None = None
    method: str = "embedding"
    text: str = ""
    embedder: str = ""
    best: TypedObject | None = None
    best_score: float | None = None
    reason: str | None = None

    @property
    def matched(self) -> bool:
        return self.object is not None

    def to_dict(self) -> dict[str, Any]:
        def name(o: TypedObject | None) -> str | None:
            return o.name if o is not None else None

        return {
            "query": self.query,
            "object": name(self.object),
            "score": self.score,
            "runner_up": name(self.runner_up),
            "runner_up_score": self.runner_up_score,
            "method": self.method,
            "text": self.text,
            "embedder": self.embedder,
            "best": name(self.best),
            "best_score": self.best_score,
            "reason": self.reason,
        }


def _describe(obj: TypedObject) -> tuple[str, str]:
    words = normalise_name(obj.name) or obj.name
    return words, f"{words} ({normalise_name(obj.type) or obj.type})"


@dataclass
class ObjectMatcher:
    """Match extracted names to world objects (see the module docstring).

    ``embedder=None`` uses all-MiniLM-L6-v2 (loaded on the first match that needs it).
    ``threshold`` is the cosine similarity a match needs; ``aliases`` rewrites normalised
    queries before embedding (pass ``{}`` to turn the pronoun step off); ``lexicon`` gives
    the synonyms and broader terms of step 5 (default: WordNet, when installed; ``None``
    turns the step off).
    """

    embedder: TextEmbedder | None = None
    threshold: float = DEFAULT_THRESHOLD
    aliases: Mapping[str, str] = field(default_factory=lambda: dict(PRONOUN_ALIASES))
    lexicon: WordNet | None = field(default_factory=default_lexicon)

    def __post_init__(self) -> None:
        if not isinstance(self.threshold, int | float) or not -1.0 <= self.threshold <= 1.0:
            raise ConfigError(
                f"ObjectMatcher: threshold must be a cosine similarity in [-1, 1], "
                f"got {self.threshold!r}"
            )
        if self.embedder is not None and not isinstance(self.embedder, TextEmbedder):
            raise ConfigError(
                "ObjectMatcher: embedder must have a name and an embed(texts) method "
                f"(ialp.augment.embed.TextEmbedder), got {type(self.embedder).__name__}"
            )
        self.aliases = {normalise_name(k): v for k, v in self.aliases.items()}

    def _embedder(self) -> TextEmbedder:
        if self.embedder is None:
            self.embedder = MiniLMEmbedder()
        return self.embedder

    def match(
        self, names: Iterable[str], world_objects: Sequence[TypedObject]
    ) -> list[ObjectMatch]:
        """One :class:`ObjectMatch` per name, in order (an empty name never matches)."""
        if isinstance(names, str):
            raise ConfigError("match() takes a list of names, not one string")
        queries = list(names)
        objects = list(dict.fromkeys(world_objects))
        for q in queries:
            if not isinstance(q, str):
                raise ConfigError(f"match(): names must be strings, got {type(q).__name__}")
        for o in objects:
            if not isinstance(o, TypedObject):
                raise ConfigError(
                    f"match(): world_objects must be TypedObject values, got {type(o).__name__}"
                )
        by_name = {o.name: o for o in objects}
        by_words: dict[str, TypedObject] = {}
        for o in objects:
            by_words.setdefault(normalise_name(o.name), o)
        out: list[ObjectMatch | None] = [None] * len(queries)
        pending: list[tuple[int, str, str]] = []  # (index, text to embed, method)
        for i, q in enumerate(queries):
            text = normalise_name(q)
            if not text:
                out[i] = ObjectMatch(q, None, 0.0, method="none", reason="empty name")
            elif not objects:
                out[i] = ObjectMatch(
                    q, None, 0.0, method="none", text=text, reason="the world reports no objects"
                )
            elif q.strip().lower() in by_name or text in by_words:
                obj = by_name.get(q.strip().lower()) or by_words[text]
                out[i] = ObjectMatch(
                    q, obj, 1.0, method="exact", text=text, best=obj, best_score=1.0
                )
            elif text in self.aliases:
                pending.append((i, self.aliases[text], "alias"))
            elif (found := self._clue_match(text, objects)) is not None:
                obj, said = found
                out[i] = ObjectMatch(
                    q, obj, 1.0, method="wordnet", text=said, best=obj, best_score=1.0
                )
            else:
                pending.append((i, text, "split" if self._split(text) else "embedding"))
        if pending:
            self._embed_matches(queries, objects, pending, out)
        return [m for m in out if m is not None]

    def _embed_matches(
        self,
        queries: list[str],
        objects: list[TypedObject],
        pending: list[tuple[int, str, str]],
        out: list[ObjectMatch | None],
    ) -> None:
        import numpy as np

        # a word WordNet lacks that is two words it has ("hatstand") is compared as those
        pending = [
            (i, self._split(t) or t, "embedding") if m == "split" else (i, t, m)
            for i, t, m in pending
        ]
        sims = self._similarities(objects, [t for _, t, _ in pending])
        for row, (i, text, method) in enumerate(pending):
            scores = sims[row]
            order = np.argsort(-scores, kind="stable")
            best = objects[int(order[0])]
            best_score = float(scores[order[0]])
            second = objects[int(order[1])] if len(order) > 1 else None
            second_score = float(scores[order[1]]) if len(order) > 1 else None
            ok = best_score >= self.threshold
            other = self._other_kind(text, best) if ok and method == "embedding" else None
            kind = self._kind_of_name(text, objects) if other is not None else None
            if kind is not None:
                # "the blue doublet" is no blue bucket, but a doublet is a *jacket*, and one
                # object's name has that head
                said = " ".join([*text.split()[:-1], _head(kind)])
                out[i] = self._by_wordnet(queries[i], kind, best_score, said)
                continue
            # "my coat" is no coat stand: a word that is only a modifier in the best name
            # is looked up in the lexicon first (the embedding's pick stays if that fails);
            # "the big blue backpack" is no blue jacket, however alike the words, and the
            # lexicon's synonyms are not tried then (they would look alike too), only what
            # the head is a kind of (above)
            modifier = _only_modifier(text, best)
            if (
                other is None
                and (not ok or modifier)
                and method == "embedding"
                and self.lexicon is not None
            ):
                found = self._lexicon_match(text, objects)
                if found is not None:
                    out[i] = self._by_wordnet(queries[i], *found)
                    continue
            if other is None and not ok:
                other = (
                    f"no object is similar enough: the best, {best.name}, scores "
                    f"{best_score:.3f} < threshold {self.threshold:.3f}"
                )
            out[i] = ObjectMatch(
                query=queries[i],
                object=best if other is None else None,
                score=best_score,
                runner_up=second,
                runner_up_score=second_score,
                method=method,
                text=text,
                embedder=self._embedder().name,
                best=best,
                best_score=best_score,
                reason=other,
            )

    def _by_wordnet(self, query: str, obj: TypedObject, score: float, said: str) -> ObjectMatch:
        """A match found through the lexicon (``said``: the words that matched)."""
        return ObjectMatch(
            query=query,
            object=obj,
            score=score,
            method="wordnet",
            text=said,
            embedder=self._embedder().name,
            best=obj,
            best_score=score,
        )

    def _similarities(self, objects: list[TypedObject], texts: list[str]) -> Any:
        """Cosine similarities (texts x objects), each object the better of its two
        descriptions."""
        import numpy as np

        embedder = self._embedder()
        descriptions = [d for o in objects for d in _describe(o)]
        wanted = [*descriptions, *texts]
        # the same object descriptions come back at every call: embed each text once
        cache = self.__dict__.setdefault("_vectors", {})
        if getattr(embedder, "per_call", False):
            cache.clear()  # its vectors compare only within one call
        new = list(dict.fromkeys(t for t in wanted if (embedder.name, t) not in cache))
        if new:
            fresh = embedder.embed(new)
            if fresh.shape[0] != len(new):
                raise ConfigError(
                    f"embedder {embedder.name!r} returned {fresh.shape[0]} vectors for "
                    f"{len(new)} texts"
                )
            for t, v in zip(new, fresh, strict=True):
                cache[(embedder.name, t)] = v
        vectors = np.stack([cache[(embedder.name, t)] for t in wanted])
        if len(cache) > 20_000:  # bounded: a long benchmark sees many phrases
            for k in list(cache)[: len(cache) // 2]:
                del cache[k]
        obj_vecs = vectors[: len(descriptions)].reshape(len(objects), 2, -1)
        query_vecs = vectors[len(descriptions) :]
        sims = np.einsum("okd,qd->qok", obj_vecs, query_vecs).max(axis=2)
        return np.clip(sims, -1.0, 1.0)  # float rounding can exceed 1 for equal texts

    def _other_kind(self, text: str, obj: TypedObject) -> str | None:
        """Step 4's guard: why ``text`` names another kind of thing than ``obj``, or None.

        Only for a query that shares with the object's name only words of colour or
        material ("the big *blue* backpack", the *blue* jacket): the shared word carries
        the similarity (a shared noun, "coat rack" and coat stand, says what it is for). The query's
        head noun and the name's (or the last two words, when WordNet knows them as one:
        "coat tree", "coat stand") must both be in WordNet, and have nothing in common —
        synonyms, or concepts up to four levels above — but the most general concepts
        (:data:`_GENERIC`): a backpack and a jacket meet only at *artifact*; a tub and a
        bucket at *vessel*. A word WordNet lacks ("hoodie") is never ruled out."""
        if self.lexicon is None or getattr(self.lexicon, "broader", None) is None:
            return None
        words = text.split()
        name = (normalise_name(obj.name) or obj.name).split()
        shared = set(words[:-1]) & set(name)
        if len(words) < 2 or not shared or name[-1].startswith(words[-1]):
            return None  # the same head, or one cut off ("the black tab- sorry, …")
        if not all(w in BASIC_COLOURS or w in COLOURS or _material(w) for w in shared):
            return None  # "coat rack", "pill organiser": a shared noun says what it is for
        if not words[-1].isalpha() or words[-1] in _VAGUE:
            return None
        ours, theirs = self._kinds(words), self._kinds(name)
        if not ours or not theirs or (ours & theirs) - _GENERIC:
            return None
        return (
            f"'{words[-1]}' is another kind of thing than {obj.name}'s '{name[-1]}' (WordNet: "
            "they meet only in the most general concepts)"
        )

    def _kind_of_name(self, text: str, objects: list[TypedObject]) -> TypedObject | None:
        """The one object whose name's head is what the query's head noun is a kind of, two
        levels up at most in WordNet ("doublet" -> *jacket*: the blue jacket; the last two
        words when WordNet knows them as one, "rain shell"), or None."""
        lexicon = self.lexicon
        words = text.split()
        if lexicon is None or not words or not words[-1].isalpha():
            return None
        compound = [" ".join(words[-2:])] if len(words) >= 2 else []
        head = next((h for h in compound if lexicon.senses(h)), words[-1])
        above = lexicon.broader(head, 2)
        heads = [o for o in objects if _head(o) in above]
        return heads[0] if len(heads) == 1 else None

    def _kinds(self, words: list[str]) -> frozenset[str]:
        """What the phrase's head names: itself, its synonyms and the concepts up to four
        levels above it (its last two words when WordNet knows them as one); empty when
        WordNet lacks it."""
        lexicon = self.lexicon
        if lexicon is None:
            return frozenset()
        for head in ([" ".join(words[-2:])] if len(words) >= 2 else []) + [words[-1]]:
            senses = lexicon.senses(head)
            if senses:
                synonyms = {w for sense in senses for w in sense.synonyms}
                return frozenset({head, *synonyms} | lexicon.broader(head, 4))
        return frozenset()

    def _clue_match(self, text: str, objects: list[TypedObject]) -> tuple[TypedObject, str] | None:
        """Step 0 of the module docstring: "the teak table" among a wooden, a black and a
        white table is the wooden one (WordNet: teak is a *wood*), "the alabaster table" the
        white one. Only for a modifier that is no word of any object's name, before a head
        noun that several objects share."""
        words = text.split()
        if len(words) == 1 and words[0].isalpha():
            return self._bare_modifier(words[0], objects)
        if len(words) > 2 and words[-2] in _COLOURED:
            words = [*words[:-2], words[-1]]  # "the charcoal-coloured table"
        clues = getattr(self.lexicon, "clues", None)
        if clues is None or len(words) < 2 or not words[-2].isalpha():
            return None
        names = [(normalise_name(o.name) or o.name).split() for o in objects]
        if any(words[-2] in n for n in names):
            return None
        same = [(o, n) for o, n in zip(objects, names, strict=True) if n[-1] == words[-1]]
        if len(same) < 2 or any(len(n) != 2 for _, n in same):
            return None
        # only names told apart by a colour or a material ("the tablet box" is no paper box
        # for having a paper sense: the pill box and the paper box differ in what they hold)
        if any(n[0] not in BASIC_COLOURS and not _material(n[0]) for _, n in same):
            return None

        def forms(modifier: str) -> set[str]:
            out = {modifier}
            if _material(modifier):
                out.add(modifier[:-2])  # wooden -> wood, golden -> gold
            if modifier in ("black", "white"):
                out.add("~dark" if modifier == "black" else "~light")
            return out

        for clue in clues(words[-2]):
            hits = [(o, n) for o, n in same if forms(n[0]) & clue]
            if len(hits) == 1:
                obj, name = hits[0]
                return obj, " ".join([*words[:-2], *name])
        return None

    def _bare_modifier(
        self, word: str, objects: list[TypedObject]
    ) -> tuple[TypedObject, str] | None:
        """Step 0 for a colour or a wood said alone ("lay it on the walnut", "the black"): the
        one object the word picks among those that share a head noun, as if that noun
        followed it. Only a basic colour or a word WordNet files under a material within two
        levels (a walnut is a *wood*): not a thing that merely has a colour ("the coal", "the
        milk": things of their own)."""
        broader = getattr(self.lexicon, "broader", None)
        if broader is None:
            return None
        names = [(normalise_name(o.name) or o.name).split() for o in objects]
        if any(word in n for n in names):
            return None
        # a material sense, not any sense ("spoon" is a golf club, a *wood*, too)
        materials = getattr(self.lexicon, "materials_above", broader)
        said_as = word in BASIC_COLOURS or bool(materials(word) & _MATERIALS)
        if not said_as:
            return None
        heads = {n[-1] for n in names if sum(1 for m in names if m[-1] == n[-1]) >= 2}
        hits = [f for h in sorted(heads) if (f := self._clue_match(f"{word} {h}", objects))]
        return hits[0] if len(hits) == 1 else None

    def _split(self, text: str) -> str | None:
        """A last word WordNet lacks, written as two words it has ("hatstand" -> "hat
        stand"), or None."""
        words = text.split()
        lemma = getattr(self.lexicon, "lemma", None)
        if lemma is None or not words or not words[-1].isalpha() or lemma(words[-1]):
            return None
        w = words[-1]
        for k in range(3, len(w) - 2):
            if lemma(w[:k]) and lemma(w[k:]):
                return " ".join([*words[:-1], w[:k], w[k:]])
        return None

    def _lexicon_match(
        self, text: str, objects: list[TypedObject]
    ) -> tuple[TypedObject, float, str] | None:
        """Step 5 of the module docstring: the object, its score and the text compared."""
        words = text.split()
        if self.lexicon is None or not words or not words[-1].isalpha():
            return None
        senses, n = self.lexicon.senses(words[-1]), 1
        if len(words) >= 2 and (whole := self.lexicon.senses(" ".join(words[-2:]))):
            # a compound WordNet knows ("clothes tree": *coat stand*) is looked up whole
            senses, n = whole, 2
        plural = words[-1].endswith("s") and not words[-1].endswith("ss")
        named = [(normalise_name(o.name) or o.name).split()[-1] for o in objects]
        heads = set(named)
        tried: list[tuple[str, str | None]] = []  # (text, the head noun its object needs)
        for sense in senses:
            tried += [(" ".join([*words[:-n], w]), None) for w in sense.synonyms]
            for h in sense.hypernyms:
                if h in heads and named.count(h) == 1 and h not in words[-1]:
                    # "anorak" -> *jacket*: the broader term is the head of one object's name
                    # only, so the query names that object in other words (but a compound
                    # of that head, "notebook", names a kind of its own)
                    tried.append((" ".join([*words[:-n], h]), None))
                elif (
                    " " in h
                    and (last := h.split()[-1]) in heads
                    and named.count(last) == 1
                    and last not in words[-1]
                ):
                    # "atlas" -> *reference book*: a compound's last word is what it is (a
                    # reference book is a book), so it names that one object the same way
                    tried.append((" ".join([*words[:-n], last]), None))
                elif h in heads and sense.gloss:
                    tried.append((sense.gloss, h))
        for sense in senses:
            # "lino": "a floor covering", what lies on the floor and is stood on as it is
            covering = re.match(r"(?:an? )?([a-z]+(?: [a-z]+)?) covering\b", sense.gloss)
            owner = [o for o in objects if covering and normalise_name(o.name) == covering[1]]
            if len(owner) == 1:
                return owner[0], 1.0, sense.gloss
        tried = list(dict.fromkeys(tried))
        if not tried:
            return None
        sims = self._similarities(objects, [t for t, _ in tried])
        best: tuple[TypedObject, float, str] | None = None
        for row, (said, head) in enumerate(tried):
            k = int(sims[row].argmax())
            score, obj = float(sims[row][k]), objects[k]
            name = (normalise_name(obj.name) or obj.name).split()
            if head and name[-1] != head:
                continue
            if (
                head is None
                and said.split()[-1] in name[:-1]
                and said.split()[-1] != name[-1]
                and not plural
            ):
                # "newspaper" -> "paper": the paper box's material, not what it is (but "my
                # tablets" -> "pill": things in the plural name the box that holds them)
                continue
            # a synonym that is a word of the name needs the threshold; one that only looks
            # or sounds like it ("flora", "floor"), or a gloss, needs the margin too
            shared = head is None and said.split()[-1] in name
            need = self.threshold + (0.0 if shared else GLOSS_MARGIN)
            if score >= need and (best is None or score > best[1]):
                best = (obj, score, said)
        if best is not None:
            return best
        return (
            self._narrower_match(words, objects)
            or self._modifier_match(words, objects)
            or self._plural_of_name(words, objects)
        )

    def _plural_of_name(
        self, words: list[str], objects: list[TypedObject]
    ) -> tuple[TypedObject, float, str] | None:
        """Step 8 of the module docstring: "my heart pills" names the pill box when nothing
        else matched: a plural head whose singular is a word of exactly one object's name
        (things in the plural name the one thing of the room made of or for them)."""
        w = words[-1]
        lemmatise = getattr(self.lexicon, "lemma", None)  # a lexicon may lack lemmas
        lemma = lemmatise(w) if lemmatise is not None else None
        if lemma is None or lemma == w or not w.endswith("s"):
            return None
        owners = [o for o in objects if lemma in (normalise_name(o.name) or o.name).split()]
        if len(owners) != 1:
            return None
        said = " ".join([*words[:-1], lemma])
        return (
            owners[0],
            max(self.threshold, float(self._similarities(owners, [lemma])[0][0])),
            said,
        )

    def _narrower_match(
        self, words: list[str], objects: list[TypedObject]
    ) -> tuple[TypedObject, float, str] | None:
        """Step 6 of the module docstring: a concept whose kinds (two levels down) include a
        word of exactly one object's name ("meds" -> medication -> dose -> *pill*)."""
        narrower = getattr(self.lexicon, "narrower", None)  # a lexicon may lack kinds
        if narrower is None or words[-1] in _VAGUE:
            return None
        below = narrower(words[-1])
        owners = {
            o.name for o in objects if set((normalise_name(o.name) or o.name).split()) & below
        }
        if len(owners) != 1:
            return None
        obj = next(o for o in objects if o.name in owners)
        word = next(w for w in (normalise_name(obj.name) or obj.name).split() if w in below)
        said = " ".join([*words[:-1], word])
        score = float(self._similarities([obj], [said])[0][0])
        return (obj, score, said) if score >= self.threshold else None

    def _modifier_match(
        self, words: list[str], objects: list[TypedObject]
    ) -> tuple[TypedObject, float, str] | None:
        """Step 7 of the module docstring: "the med case" names the pill box when "med"
        names, through its kinds, a word of exactly one object's name (medication -> pill)
        and "case" is, in one of its senses, a kind of what that object's head noun first
        means (a box is a container; so is a case)."""
        broader = getattr(self.lexicon, "broader", None)
        narrower = getattr(self.lexicon, "narrower", None)
        if broader is None or narrower is None or len(words) < 2 or words[-2] in _VAGUE:
            return None
        # its kinds, and what it is a kind of ("capsule" -> *pill*: "the capsule case")
        kinds = narrower(words[-2]) | broader(words[-2], 1) | {words[-2]}
        owners = [
            o for o in objects if set((normalise_name(o.name) or o.name).split()[:-1]) & kinds
        ]
        # "the tablet box": a writing tablet is *paper*, but "tablet" is also another word
        # for a pill: a modifier whose synonyms name another object's modifier is no clue
        senses = self.lexicon.senses(words[-2]) if self.lexicon is not None else ()
        same = {w for sense in senses for w in sense.synonyms}
        if any(
            set((normalise_name(o.name) or o.name).split()[:-1]) & same
            for o in objects
            if o not in owners
        ):
            return None
        if len(owners) != 1:
            return None
        obj = owners[0]
        name = (normalise_name(obj.name) or obj.name).split()
        senses = self.lexicon.senses(name[-1]) if self.lexicon is not None else ()
        if not senses or not set(senses[0].hypernyms) & broader(words[-1]):
            return None
        word = next(w for w in name[:-1] if w in kinds)
        said = " ".join([*words[:-2], word, words[-1]])
        score = float(self._similarities([obj], [said])[0][0])
        return (obj, score, said) if score >= self.threshold else None


def _material(word: str) -> bool:
    """Whether ``word`` is an adjective of what a thing is made of ("wooden", "golden")."""
    return word.endswith("en") and word[:-2] in _MATERIALS


#: Words after a colour that say it is one ("charcoal-coloured").
_COLOURED = frozenset({"coloured", "colored", "colour", "color", "toned", "tinted", "hued"})

_MATERIALS = frozenset({"wood", "gold", "wool", "lead", "oak", "ash", "flax", "earth"})


def _only_modifier(text: str, obj: TypedObject) -> bool:
    """Whether the last word of ``text`` is a word of ``obj``'s name but not its head noun
    ("coat" and the coat stand)."""
    words, name = text.split(), (normalise_name(obj.name) or obj.name).split()
    return bool(words) and len(name) > 1 and words[-1] in name[:-1] and words[-1] != name[-1]


def _head(obj: TypedObject) -> str:
    """The last word of ``obj``'s name ("blue_jacket": jacket)."""
    return (normalise_name(obj.name) or obj.name).split()[-1]


#: Words too vague for step 6 ("the thing" is no kind of pill box).
_VAGUE = frozenset({"thing", "things", "stuff", "object", "objects", "item", "items", "one"})

#: Concepts so general that sharing them says nothing of what a thing is (step 4's guard).
_GENERIC = frozenset(
    {"artifact", "artefact", "instrumentality", "instrumentation", "unit", "whole", "object"}
    | {"physical object", "physical entity", "entity", "abstraction", "abstract entity"}
    | {"matter", "substance", "thing", "part", "portion", "piece", "device", "commodity"}
    | {"goods", "trade good", "causal agent", "cause", "causal agency", "group", "grouping"}
)


def task_objects(matches: Iterable[ObjectMatch]) -> tuple[TypedObject, ...]:
    """The matched objects, de-duplicated, in the order of the matches (the task's objects
    for the planner's problem)."""
    return tuple(dict.fromkeys(m.object for m in matches if m.object is not None))
