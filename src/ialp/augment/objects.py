"""Task objects: the LLM extracts them from the instruction, the matcher grounds them.

The prompt follows the IALP paper's "extract objects" prompt (in ialp's words): the answer is
a JSON object with the object to act on, the related object that helps to find it, and the
other objects the task needs (where the object must go), multi-word names joined with ``_``::

    {"object_name": "paper_box", "related_object_name": "wooden_table",
     "other_object_names": ["black_table"]}

With ``constrained=True`` a GBNF grammar admits only that shape (lower-case names, at most
:data:`MAX_OTHER_OBJECTS` other objects), so even a 135M model answers valid JSON; the answer
is validated either way, and an invalid one is an explicit result (``error`` set, raw text
kept), never an exception. :func:`ground_objects` then matches the names to the objects the
world reports (:class:`~ialp.augment.matching.ObjectMatcher`).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ialp.augment.matching import ObjectMatch, ObjectMatcher, task_objects
from ialp.errors import ConfigError
from ialp.llm import Backend, Completion, Message, Prompt
from ialp.pddl.model import TypedObject
from ialp.pddl.text import strip_wrappers

__all__ = [
    "EXAMPLE",
    "MAX_NAME_CHARS",
    "MAX_OTHER_OBJECTS",
    "OBJECT_KEYS",
    "ExtractedObjects",
    "ObjectExtraction",
    "TaskObjects",
    "extract_objects",
    "ground_objects",
    "object_grammar",
    "object_prompt",
    "parse_extraction",
]

OBJECT_KEYS = ("object_name", "related_object_name", "other_object_names")
MAX_OTHER_OBJECTS = 5
MAX_NAME_CHARS = 24

_NAME = re.compile(r"[a-z][a-z0-9_]*")

RULES = """Name the objects a robot instruction is about, as JSON:
- "object_name": the object the robot has to act on;
- "related_object_name": the object that tells where to find it (what it is on or in now), \
or "" if the instruction names none;
- "other_object_names": the other objects needed to carry out the instruction, such as the \
place where the object has to go ([] if there are none).
Write names in lower case and join the words of a name with "_" ("black table" becomes \
"black_table"). Answer with the JSON object only, without a markdown code fence."""

#: The worked example (its own objects, none of the tasks'): instruction and answer.
EXAMPLE = (
    "Put the red cup from the desk into the kitchen sink.",
    '{"object_name": "red_cup", "related_object_name": "desk", '
    '"other_object_names": ["kitchen_sink"]}',
)


def object_prompt(instruction: str) -> tuple[Message, ...]:
    """The extraction chat: the rules with the example instruction, the example answer as
    the assistant's turn, then the real instruction."""
    if not isinstance(instruction, str) or not instruction.strip():
        raise ConfigError("the instruction must be a non-empty string")
    return (
        Message("user", f"{RULES}\n\nThe instruction: {EXAMPLE[0]}"),
        Message("assistant", EXAMPLE[1]),
        Message("user", f"The instruction: {instruction.strip()}"),
    )


def object_grammar(
    *, max_other: int = MAX_OTHER_OBJECTS, max_name_chars: int = MAX_NAME_CHARS
) -> str:
    """A GBNF grammar for exactly the answer's JSON shape, in one line."""
    if not isinstance(max_other, int) or max_other < 0:
        raise ConfigError(f"max_other must be an integer >= 0, got {max_other!r}")
    if not isinstance(max_name_chars, int) or max_name_chars < 1:
        raise ConfigError(f"max_name_chars must be an integer >= 1, got {max_name_chars!r}")
    more = f' ( ", " name ){{0,{max_other - 1}}}' if max_other > 1 else ""
    others = f" ( name{more} )?" if max_other > 0 else ""
    return "\n".join(
        [
            'root ::= "{\\"object_name\\": " name ", \\"related_object_name\\": " optname '
            f'", \\"other_object_names\\": ["{others} "]}}"',
            'name ::= "\\"" word "\\""',
            'optname ::= "\\"" word? "\\""',
            f"word ::= [a-z] [a-z0-9_]{{0,{max_name_chars - 1}}}",
            "",
        ]
    )


@dataclass(frozen=True)
class ExtractedObjects:
    """The validated answer: names as the instruction says them (not yet world objects)."""

    object_name: str
    related_object_name: str
    other_object_names: tuple[str, ...]

    def names(self) -> tuple[str, ...]:
        """All names, de-duplicated, in the order object, related object, others."""
        return tuple(
            dict.fromkeys(
                n
                for n in (self.object_name, self.related_object_name, *self.other_object_names)
                if n
            )
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "object_name": self.object_name,
            "related_object_name": self.related_object_name,
            "other_object_names": list(self.other_object_names),
        }


@dataclass(frozen=True)
class ObjectExtraction:
    """The result of :func:`extract_objects`: ``objects`` when the answer was valid, else
    ``error`` says what was wrong; ``text`` is the raw answer either way."""

    objects: ExtractedObjects | None
    text: str
    error: str | None
    prompt: Prompt
    completions: tuple[Completion, ...]
    constrained: bool = False

    @property
    def ok(self) -> bool:
        return self.objects is not None

    def names(self) -> tuple[str, ...]:
        """The extracted names (object, related, others; ``()`` when the answer was invalid)."""
        return self.objects.names() if self.objects is not None else ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "objects": self.objects.to_dict() if self.objects else None,
            "text": self.text,
            "error": self.error,
            "constrained": self.constrained,
            "completions": [c.to_dict() for c in self.completions],
        }


def _clean_name(value: Any, key: str, *, allow_empty: bool) -> str:
    if value is None and allow_empty:
        return ""
    if not isinstance(value, str):
        raise ValueError(f'"{key}" must be a string, got {type(value).__name__} {value!r}')
    name = re.sub(r"[\s\-]+", "_", value.strip().lower())
    name = re.sub(r"_+", "_", name).strip("_")
    if not name:
        if allow_empty:
            return ""
        raise ValueError(f'"{key}" is empty; it must name an object, e.g. "paper_box"')
    if not _NAME.fullmatch(name):
        raise ValueError(
            f'"{key}" is {value!r}, which is not an object name: use letters, digits and "_", '
            'starting with a letter, e.g. "black_table"'
        )
    return name


def _load_json(text: str) -> Any:
    t = strip_wrappers(text)
    try:
        return json.loads(t)
    except json.JSONDecodeError as first:
        start, end = t.find("{"), t.rfind("}")
        if 0 <= start < end:
            try:
                return json.loads(t[start : end + 1])
            except json.JSONDecodeError:
                pass
        raise ValueError(f"the answer is not JSON ({first.msg} at character {first.pos})") from None


def parse_extraction(text: str) -> ExtractedObjects:
    """Validate an answer; ``ValueError`` says what is wrong and what is accepted."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(
            "the answer is empty; expected a JSON object with " + ", ".join(OBJECT_KEYS)
        )
    data = _load_json(text)
    if not isinstance(data, Mapping):
        raise ValueError(
            f"the answer is a JSON {type(data).__name__}, not an object with keys "
            + ", ".join(OBJECT_KEYS)
        )
    missing = [k for k in OBJECT_KEYS if k not in data]
    extra = [k for k in data if k not in OBJECT_KEYS]
    if missing or extra:
        parts = []
        if missing:
            parts.append("missing key(s) " + ", ".join(missing))
        if extra:
            parts.append("unknown key(s) " + ", ".join(map(str, extra)))
        raise ValueError("; ".join(parts) + "; accepted keys: " + ", ".join(OBJECT_KEYS))
    obj = _clean_name(data["object_name"], "object_name", allow_empty=False)
    related = _clean_name(data["related_object_name"], "related_object_name", allow_empty=True)
    others_raw = data["other_object_names"]
    if others_raw is None:
        others_raw = []
    if not isinstance(others_raw, list):
        raise ValueError(
            f'"other_object_names" must be a list of strings, got {type(others_raw).__name__}'
        )
    others = tuple(
        _clean_name(v, f"other_object_names[{i}]", allow_empty=False)
        for i, v in enumerate(others_raw)
    )
    return ExtractedObjects(obj, related, tuple(dict.fromkeys(others)))


def extract_objects(
    backend: Backend,
    instruction: str,
    *,
    constrained: bool = True,
    seed: int = 0,
    temperature: float = 0.0,
    max_tokens: int = 256,
) -> ObjectExtraction:
    """Ask ``backend`` for the task objects of ``instruction`` (one ``generate`` call).

    The answer is greedy by default (``temperature=0``). An invalid answer (not JSON, wrong
    keys, bad names, cut off) gives ``objects=None`` and ``error``; backend failures raise.
    """
    prompt = object_prompt(instruction)
    grammar = object_grammar() if constrained else None
    completions = backend.generate(
        prompt,
        n=1,
        max_tokens=max_tokens,
        temperature=temperature,
        grammar=grammar,
        seed=seed,
    )
    c = completions[0]
    error: str | None = None
    objects: ExtractedObjects | None = None
    try:
        objects = parse_extraction(c.text)
    except ValueError as e:
        error = str(e)
    if not c.complete and objects is None:
        error = f"{c.issue}: {error}" if error else c.issue
    return ObjectExtraction(objects, c.text, error, prompt, tuple(completions), constrained)


@dataclass(frozen=True)
class TaskObjects:
    """Extracted names grounded in the world's objects.

    ``object``/``related``/``others`` are the matched world objects of each role (``None`` or
    left out where a name matched nothing); ``matches`` has one entry per extracted name, in
    the order object, related, others; ``objects`` is the task's object set (de-duplicated).
    """

    object: TypedObject | None
    related: TypedObject | None
    others: tuple[TypedObject, ...]
    matches: tuple[ObjectMatch, ...]
    objects: tuple[TypedObject, ...]

    @property
    def unmatched(self) -> tuple[ObjectMatch, ...]:
        return tuple(m for m in self.matches if not m.matched)

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object.name if self.object else None,
            "related": self.related.name if self.related else None,
            "others": [o.name for o in self.others],
            "objects": [o.name for o in self.objects],
            "matches": [m.to_dict() for m in self.matches],
        }


def ground_objects(
    extraction: ObjectExtraction | ExtractedObjects,
    world_objects: Sequence[TypedObject],
    matcher: ObjectMatcher | None = None,
) -> TaskObjects:
    """Match the extracted names to ``world_objects`` (``matcher=None``: all-MiniLM-L6-v2)."""
    if isinstance(extraction, ObjectExtraction):
        if extraction.objects is None:
            raise ConfigError(
                f"the object extraction failed ({extraction.error}); there are no names to "
                "ground: check extraction.ok first"
            )
        extracted = extraction.objects
    elif isinstance(extraction, ExtractedObjects):
        extracted = extraction
    else:
        raise ConfigError(
            "ground_objects() takes an ObjectExtraction or ExtractedObjects, got "
            f"{type(extraction).__name__}"
        )
    matcher = matcher if matcher is not None else ObjectMatcher()
    roles = [extracted.object_name]
    if extracted.related_object_name:
        roles.append(extracted.related_object_name)
    roles.extend(extracted.other_object_names)
    matches = matcher.match(roles, world_objects)
    obj = matches[0].object
    rest = matches[1:]
    related = None
    if extracted.related_object_name:
        related, rest = rest[0].object, rest[1:]
    others = tuple(dict.fromkeys(m.object for m in rest if m.object is not None))
    return TaskObjects(obj, related, others, tuple(matches), task_objects(matches))


# -- objects named by the instruction, found by embeddings ------------------------------------

_EDGE_WORDS = frozenset(
    [
        "a",
        "an",
        "the",
        "it",
        "its",
        "to",
        "on",
        "in",
        "from",
        "of",
        "and",
        "with",
        "at",
        "into",
        "onto",
        "me",
        "my",
        "your",
        "this",
        "that",
    ]
)


def instruction_phrases(instruction: str, max_words: int = 3) -> list[str]:
    """The instruction's word n-grams (1 to ``max_words``) that do not start or end with a
    function word: the phrases that can name an object ("paper box", "black table", "me")."""
    words = re.findall(r"[a-z0-9]+", instruction.lower())
    out: dict[str, None] = {}
    for n in range(1, max_words + 1):
        for i in range(len(words) - n + 1):
            gram = words[i : i + n]
            if n > 1 and (gram[0] in _EDGE_WORDS or gram[-1] in _EDGE_WORDS):
                continue
            if n == 1 and gram[0] in _EDGE_WORDS and gram[0] not in ("me",):
                continue
            out.setdefault(" ".join(gram))
    return list(out)


def instruction_objects(
    instruction: str,
    world_objects: Sequence[TypedObject],
    matcher: ObjectMatcher | None = None,
    *,
    threshold: float = 0.8,
) -> tuple[tuple[TypedObject, ...], list[ObjectMatch]]:
    """World objects that some phrase of the instruction names with similarity >= ``threshold``.

    This complements the LLM's extraction: a small model may name the wrong roles or miss an
    object, while the embedding model still finds "paper box" in the sentence. Returns the
    objects (in world order) and the matches that selected them.
    """
    matcher = matcher if matcher is not None else ObjectMatcher()
    phrases = instruction_phrases(instruction)
    if not phrases:
        return (), []
    matches = matcher.match(phrases, world_objects)
    keep = [m for m in matches if m.object is not None and m.score >= threshold]
    chosen = {m.object.name for m in keep if m.object is not None}
    return tuple(o for o in world_objects if o.name in chosen), keep
