"""Choosing the goal of a read instruction (:func:`ialp.augment.reading.read_instruction`):
step 5 of that module's docstring.

Each request contributes its first reading that is type-correct over the task objects and
reachable from the believed state (:class:`GoalSpace`); a later request that cannot hold
together with an earlier one replaces it (the instruction's last word on an object counts),
unless the earlier request has another reading the later one leaves standing. The score of a
goal is the sum, over the requests it satisfies, of the matched pattern's length minus the
words skipped; every other candidate of the goal space is listed with its score.
"""

from __future__ import annotations

import functools
import logging
import re
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any

from ialp.errors import IalpError
from ialp.pddl.invariants import Invariants, invariants
from ialp.pddl.logic import And, Atom, Formula, Not, Or, holds
from ialp.pddl.model import Domain, State, TypedObject
from ialp.pddl.phrases import ANY, NOW, PATIENT
from ialp.pddl.text import parse_goal

#: ``Reading`` below is :class:`ialp.augment.reading.Reading` (not imported: that module
#: imports this one).
Reading = Any

__all__ = ["FORBIDDING", "WEAK_MATCH", "GoalReading", "GoalSpace", "choose_goal"]

log = logging.getLogger(__name__)

#: a noun phrase matched below this may be something the world lacks (said in the error of
#: a request no reading of which can be reached)
WEAK_MATCH = 0.6

#: Words of a request that forbids a relation rather than ending one ("X mustn't be on Y"):
#: it says nothing of what holds now, and its first reading stands even when it holds already.
FORBIDDING = frozenset({"shouldn't", "mustn't", "can't", "cannot", "never", "won't"})


@dataclass(frozen=True)
class GoalReading:
    """The goal read from the instruction, or why there is none.

    ``goal`` is ``None`` with ``error`` set when the instruction names something the world
    lacks, asks for nothing the phrases know (``unread``: the caller may fall back to
    scoring), or when no reading of a request is reachable. ``candidates`` are the goal
    space's candidates with their scores, best first; ``rejected`` the readings left out and
    why.
    """

    goal: Formula | None
    text: str
    error: str = ""
    unread: bool = False
    candidates: tuple[tuple[str, float], ...] = ()
    rejected: tuple[tuple[str, str], ...] = ()
    reading: Reading | None = None
    method: str = "read"
    unmet: tuple[str, ...] = ()  # requests none of whose readings is reachable

    def ok(self) -> bool:
        return self.goal is not None

    def to_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "goal": self.text or None,
            "error": self.error,
            "unread": self.unread,
            "candidates": [{"text": t, "score": s} for t, s in self.candidates[:12]],
            "n_candidates": len(self.candidates),
            "rejected": [{"text": t, "why": w} for t, w in self.rejected],
            "unmet": list(self.unmet),
            "reading": self.reading.to_dict() if self.reading else None,
        }


#: Why an earlier request is left out for a later one (see :func:`choose_goal`): the two are
#: not reachable together over the objects at hand.
CLASH = "cannot hold together with the later"


class GoalSpace:
    """The goal space over the task objects and the believed state: a formula is admissible
    when it is type-correct, relaxed-reachable (every atom it needs is added by some action
    whose precondition is relaxed-reachable; a negation by an action that deletes it) and no
    two of its literals are mutex (see :meth:`mutex`)."""

    def __init__(
        self,
        domain: Domain,
        objects: Sequence[TypedObject],
        state: State,
        unseen: Sequence[TypedObject] = (),
    ):
        from ialp.pddl.semantics import semantics_for

        self.domain = domain
        self.objects = tuple(objects)
        # objects nothing was perceived of yet: their grounding facts are taken as possible
        names = {o.name for o in unseen}
        self.state = State.of(
            set(state.atoms)
            | {
                a
                for a in _unary_atoms(domain, unseen, domain.with_role("grounding"))
                if a.args[0] in names
            }
        )
        self.sem = semantics_for(domain, tuple(sorted(set(objects))))
        self._reached, self._deletable = self._relax()

    def parse(self, text: str) -> tuple[Formula | None, str]:
        kept = re.fullmatch(r"\(\s*" + NOW + r"\s+(.*)\)\s*", text.strip(), flags=re.S)
        if kept:  # "(now (opened ?x))": the literal as the robot believes it now, kept so
            f, why = self.parse(kept.group(1))
            if f is None:
                return None, why
            return (f if holds(f, self.state.atoms) else Not(f)), ""
        if "?" + ANY in text:
            return self._as_any(text)
        if "?" + NOW in text:
            return self._as_now(text)
        try:
            return parse_goal(text, self.domain, self.objects), ""
        except IalpError as e:
            return None, getattr(e, "reason", None) or str(e)

    def _as_any(self, text: str) -> tuple[Formula | None, str]:
        """``text`` with each ``?any_TYPE`` variable made each object of that type: one
        reading per object, joined by "or" ("on a shelf": on any of them)."""
        var = re.search(r"\?(" + ANY + r"([a-z0-9_-]+))", text)
        if var is None:
            return None, f"{text}: a ?{ANY} variable needs a type"
        kind = var.group(2)
        if kind not in self.domain.types and kind != "object":
            return None, f"{text}: ?{var.group(1)} names no type of the domain"
        found: list[Formula] = []
        why = ""
        for o in self.objects:
            if not self.domain.is_subtype(o.type, kind):
                continue
            f, why = self.parse(re.sub(r"\?" + var.group(1) + r"\b", o.name, text))
            if f is not None:
                found.append(f)
        if not found:
            return None, why or f"the problem has no object of type {kind}"
        return (found[0] if len(found) == 1 else Or(tuple(found))), ""

    def _as_now(self, text: str) -> tuple[Formula | None, str]:
        """``text`` with its ``?now`` variables bound so that the atoms they are in hold in
        the believed state ("(not (on ?x ?now))": off what it is on now), or why none does."""
        names = sorted(set(re.findall(r"\?(" + NOW + r"[a-z0-9_]*)", text)))
        objs = [o.name for o in self.objects]
        found: list[Formula] = []  # "clear the table": each thing on it now
        for combo in product(objs, repeat=len(names)):
            ground = text
            for var, obj in zip(names, combo, strict=True):
                ground = re.sub(r"\?" + var + r"\b", obj, ground)
            try:
                f = parse_goal(ground, self.domain, self.objects)
                now = [parse_goal(a, self.domain, self.objects) for a in _now_atoms(text, combo)]
            except IalpError:
                continue
            if all(holds(a, self.state.atoms) for a in now):
                found.append(f)
        if found:
            return _conj(found), ""
        return None, f"nothing the robot believes makes {text} true now"

    def _relax(self) -> tuple[set[Atom], set[Atom]]:
        reached = set(self.state.atoms)
        deletable: set[Atom] = set()
        infos = [self.sem.info(a) for a in self.sem.ground_actions]
        done: set[int] = set()
        changed = True
        while changed:
            changed = False
            for k, info in enumerate(infos):
                if k in done or not _relaxed_holds(info.precondition, reached, self.state):
                    continue
                done.add(k)
                for eff in info.effects:
                    atom = eff.literal.atom
                    if eff.literal.positive and atom not in reached:
                        reached.add(atom)
                        changed = True
                    elif not eff.literal.positive:
                        deletable.add(atom)
        return reached, deletable

    def reachable(self, f: Formula) -> bool:
        for lit in _literals(f):
            if isinstance(lit, Or):  # one way to make it true is enough
                if not any(self.reachable(x) for x in lit.args):
                    return False
                continue
            if isinstance(lit, Not):
                if lit.arg in self.state.atoms and lit.arg not in self._deletable:
                    return False
            elif lit not in self._reached:
                return False
        lits = _literals(f)
        for i, a in enumerate(lits):
            for b in lits[i + 1 :]:
                if self.mutex(a, b):
                    return False
        return True

    def vacuous(self, f: Formula) -> bool:
        """``f`` only denies relations that no action of the domain ever makes true or
        false and that do not hold now ("(not (in user drawer))": nothing puts the user in
        the drawer or takes the user out): a request it cannot be. Preconditions are not
        looked at, and an atom some action ends may hold (what the robot believes before it
        has looked around may lack relations that hold: the jacket on the coat stand)."""
        lits = _literals(f)
        if not lits or not all(isinstance(x, Not) and isinstance(x.arg, Atom) for x in lits):
            return False
        if "_touched" not in self.__dict__:
            self._touched = {
                e.literal.atom for a in self.sem.ground_actions for e in self.sem.info(a).effects
            }
        return all(x.arg not in self._touched and x.arg not in self.state.atoms for x in lits)

    @functools.cached_property
    def invariants(self) -> Invariants:
        """The domain's proved mutex groups that the believed state satisfies."""
        return invariants(self.domain, self.objects).holding_in(self.state.atoms)

    def mutex(self, a: Formula, b: Formula) -> bool:
        """``a`` and ``b`` cannot hold together: opposite literals, two atoms of one of the
        domain's proved mutex groups, or every action that makes either true makes the other
        false (and they do not both hold now)."""
        if a == Not(b) or b == Not(a):
            return True
        if (
            isinstance(a, Atom)
            and isinstance(b, Atom)
            and a != b
            and not self.invariants.admits((a, b))
        ):
            return True  # "the book on the black table" and "on the shelf": one support at a time
        if _lit_holds(a, self.state) and _lit_holds(b, self.state):
            return False
        return self._clobbers(a, b) and self._clobbers(b, a)

    def settles(self, g: Formula, f: Formula) -> bool:
        """Some action that makes a literal of ``g`` true also changes an atom of ``f``:
        bringing ``g`` about decides ``f`` ("don't carry the box any more; set it on the
        table": setting it down ends the carrying)."""
        atoms = {x.arg if isinstance(x, Not) else x for x in _literals(f)}
        for ga in self.sem.ground_actions:
            effs = self.sem.info(ga).effects
            if any(_makes(e, lit) for lit in _literals(g) for e in effs) and any(
                e.literal.atom in atoms for e in effs
            ):
                return True
        return False

    def may_end(self, a: Formula, b: Formula) -> bool:
        """Some action that makes ``a`` true can make ``b`` false (an effect, conditional or
        not)."""
        for ga in self.sem.ground_actions:
            effs = self.sem.info(ga).effects
            if any(_makes(e, a) for e in effs) and any(_makes(e, _negate(b)) for e in effs):
                return True
        return False

    def _clobbers(self, a: Formula, b: Formula) -> bool:
        """Every action that makes ``a`` true makes ``b`` false (vacuous when none does and
        ``a`` is false now: then ``a`` can only come from elsewhere, which says nothing)."""
        makers = 0
        for ga in self.sem.ground_actions:
            effs = self.sem.info(ga).effects
            # effects whose condition holds in what the robot believes ("move" brings the robot
            # to the door only when it carries the door: moving away from the user need not
            # bring it to the door, while moving to the door does end being at the user)
            effs = [e for e in effs if holds(e.cond, self.state.atoms)]
            if not any(_makes(e, a) for e in effs):
                continue
            makers += 1
            if not any(_makes(e, _negate(b)) for e in effs):
                return False
        return makers > 0


def _unary_atoms(
    domain: Domain, objects: Sequence[TypedObject], predicates: Sequence[str]
) -> list[Atom]:
    out = []
    for pred in predicates:
        params = domain.predicates[pred]
        if len(params) != 1:
            continue
        out += [Atom(pred, (o.name,)) for o in objects if domain.is_subtype(o.type, params[0].type)]
    return out


def _literals(f: Formula) -> list[Formula]:
    if isinstance(f, And):
        return [x for part in f.args for x in _literals(part)]
    return [f]


def _negate(f: Formula) -> Formula:
    return f.arg if isinstance(f, Not) else Not(f)


def _lit_holds(f: Formula, state: State) -> bool:
    if isinstance(f, Not):
        return f.arg not in state.atoms
    return f in state.atoms


def _makes(eff: Any, lit: Formula) -> bool:
    if isinstance(lit, Not):
        return (not eff.literal.positive) and eff.literal.atom == lit.arg
    return eff.literal.positive and eff.literal.atom == lit


def _relaxed_holds(f: Formula, reached: set[Atom], state: State) -> bool:
    """``f`` in the delete relaxation: atoms once reached stay; a negative literal is taken
    as reachable (the relaxation ignores deletes)."""
    if isinstance(f, Atom):
        return f in reached
    if isinstance(f, Not):
        return True
    if isinstance(f, And):
        return all(_relaxed_holds(x, reached, state) for x in f.args)
    if isinstance(f, Or):
        return any(_relaxed_holds(x, reached, state) for x in f.args)
    return True


def _conj(parts: Sequence[Formula]) -> Formula:
    flat: list[Formula] = []
    for p in parts:
        for q in p.args if isinstance(p, And) else (p,):
            if q not in flat:
                flat.append(q)
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def _open_choices(requests: Sequence[Any]) -> list[Any]:
    """The requests without a choice that leaves everything open ("hold it or put it down,
    I don't mind": a request and, as its alternative, its negation ask for nothing)."""

    def first(r: Any) -> str:
        return " ".join(r.readings[0].split()) if r.readings else ""

    out: list[Any] = []
    for r in requests:
        if (
            out
            and r.alternative
            and not out[-1].alternative
            and first(r)
            and first(out[-1])
            and (first(r) == f"(not {first(out[-1])})" or first(out[-1]) == f"(not {first(r)})")
        ):
            out.pop()
            continue
        out.append(r)
    return out


def choose_goal(
    reading: Reading,
    domain: Domain,
    objects: Sequence[TypedObject],
    state: State,
) -> GoalReading:
    """The goal of ``reading`` over ``objects`` from the believed ``state``."""
    if reading.missing:
        names = ", ".join(repr(m) for m in reading.missing)
        return GoalReading(
            None,
            "",
            f"the instruction names {names}, which matches nothing the robot sees (the "
            f"problem's objects: {', '.join(o.name for o in objects)})",
            reading=reading,
        )
    if not reading.requests:
        return GoalReading(
            None, "", "the domain's phrases find no request in the instruction", unread=True,
            reading=reading,
        )  # fmt: skip
    space = GoalSpace(domain, tuple(objects), state)
    rejected: list[tuple[str, str]] = []
    # reading, quality, patient, the request's other readings
    chosen: list[tuple[Formula, float, str | None, list[Formula]]] = []
    failures: list[str] = []
    # what the robot holds: the predicates the domain's roles say its gripper senses
    grip = {n for n, r in domain.roles.items() if r.mechanism == "gripper"}
    asked = _open_choices(reading.requests)
    for i, req in enumerate(asked):
        if req.unknown:
            rejected.append((req.phrase, f"names {', '.join(req.unknown)}: not in the scene"))
            continue
        pick: Formula | None = None
        done: Formula | None = None  # the first reading that holds already
        forbids = bool(set(re.split(r"[\s|]+", req.phrase)) & FORBIDDING)
        others: list[Formula] = []  # the request's later readings that could be meant
        for text in req.readings:
            f, why = space.parse(text)
            if f is None:
                rejected.append((text, why))
                continue
            if not space.reachable(f):
                rejected.append((text, "no plan reaches it from what the robot believes"))
                continue
            negative = all(isinstance(x, Not) for x in _literals(f))
            if negative and done is None and not forbids and holds(f, state.atoms):
                # "remove the pill box from the drawer" where it is in, not on, the drawer:
                # a "no longer" that is so already asks for nothing; a later reading wins
                done = f
                continue
            if pick is None:
                pick = f
            else:
                others.append(f)
        pick = pick if pick is not None else done
        if isinstance(pick, Atom) and pick.predicate in grip:
            # "get the pill box out of the drawer, set it down anywhere": where it came from
            # is what stays asked for when a later request lets go of it
            for st in reading.statements:
                if st.clause != req.clause or st.subject not in pick.args:
                    continue
                g, _ = space.parse(f"(not {st.readings[0]})")
                if g is not None and space.reachable(g) and g not in others:
                    others.append(g)
        if pick is None:
            # a name matched only weakly may be something the room lacks ("my nightstand"
            # is not the drawer): say so
            bound = {o for _, o in req.binding}
            weak = [
                f"{m.text!r} is only weakly like {m.object} ({m.score:.2f})"
                for m in reading.mentions
                if m.object in bound and m.how == "noun phrase" and m.score < WEAK_MATCH
            ]
            failures.append(
                f"{req.phrase!r} ({', '.join(req.readings)})"
                + (f": {'; '.join(dict.fromkeys(weak))}" if weak else "")
            )
            continue
        patient = dict(req.binding).get(PATIENT)
        if (
            chosen
            and isinstance(chosen[-1][0], Or)
            and isinstance(pick, Not)
            and pick.arg in chosen[-1][0].args
        ):
            # "on one of the tables, just not the black one": that one is not an option
            f, q, who, _ = chosen[-1]
            left = tuple(x for x in f.args if x != pick.arg)
            chosen[-1] = (left[0] if len(left) == 1 else Or(left), q, who, [])
            continue
        if (
            chosen
            and isinstance(chosen[-1][0], Or)
            and pick in chosen[-1][0].args
            and not (i + 1 < len(asked) and asked[i + 1].alternative)
        ):
            # "pick up the jacket or the book, which one does not matter; hold it in your
            # hand", "open the door OR grab my pills and hold onto them": the request says
            # again what one alternative asks, not something asked besides the choice ("on a
            # table: the wooden one or the white one" narrows the choice, below)
            rejected.append((str(pick), f"one alternative of {chosen[-1][0]} already"))
            continue
        if req.within and chosen and isinstance(chosen[-1][0], Or):
            # "either hand it to me, or put it on the table and shut the drawer": the last
            # alternative has one more part
            f, q, _, _ = chosen[-1]
            options = (*f.args[:-1], _conj([f.args[-1], pick]))
            chosen[-1] = (Or(options), max(q, req.quality), None, [])
            continue
        if req.within and chosen and not req.alternative:
            # "either put X on A and Y on B, or ...": the first alternative has two parts
            f, q, _, _ = chosen[-1]
            chosen[-1] = (_conj([f, pick]), max(q, req.quality), None, [])
            continue
        if req.alternative and chosen:
            # "on the white table or on the shelf": either will do
            f, q, _, _ = chosen[-1]
            options = (*f.args, pick) if isinstance(f, Or) else (f, pick)
            chosen[-1] = (Or(tuple(options)), max(q, req.quality), None, [])
            continue
        if req.each and chosen and isinstance(chosen[-1][0], Or) and len(chosen[-1][0].args) == 2:
            # "pick up the pill box or the book and hold on to it": each alternative with its
            # own thing
            other = next(
                (
                    g
                    for g, _ in (space.parse(t) for t in req.each)
                    if g is not None and space.reachable(g)
                ),
                None,
            )
            if other is not None:
                f, q, _, _ = chosen[-1]
                first, second = f.args
                chosen[-1] = (Or((_conj([first, other]), _conj([second, pick]))), q, None, [])
                continue
        # a later request replaces earlier ones it cannot hold together with, and an earlier
        # "off"/"out of" about the same object: "take the jacket off the stand and put it on
        # the table" asks where the jacket ends up
        kept: list[tuple[Formula, float, str | None, list[Formula]]] = []
        for f, q, who, alts in chosen:
            if _clash(space, f, pick):
                # "carry the book to the table and hold on to it there": the earlier request
                # had another reading (carried there) that the later one leaves standing
                fit = next(
                    (
                        g
                        for g in alts
                        if not _clash(space, g, pick) and not _placed_elsewhere(g, pick)
                    ),
                    None,
                )
                if fit is not None:
                    rejected.append((str(f), f"the later {pick} leaves the reading {fit}"))
                    kept.append((fit, q, who, []))
                    continue
                rejected.append((str(f), f"{CLASH} {pick}"))
                continue
            if (
                who is not None
                and who == patient
                and all(isinstance(x, Not) for x in _literals(f))
                # ("off the black table, just not onto the white one" keeps both)
                and (
                    any(not isinstance(x, Not) for x in _literals(pick))
                    or all(_lit_holds(x, space.state) for x in _literals(f))
                )
                and (_relocates(f, pick, who) or space.settles(pick, f))
                # ("put it down. Not on the shelf though": still put down, just not there)
                and not (_lets_go(f, grip) and all(isinstance(x, Not) for x in _literals(pick)))
                # ("set it down, just not on the shelf, and don't keep holding it", "not on
                # the shelf, not on the table either": letting go, or denying one more place
                # of the same kind, says nothing of where)
                and not _lets_go(pick, grip)
                and not _denies_more(f, pick)
            ):
                rejected.append((str(f), f"the later {pick} says where {who} ends up"))
                continue
            if _placed_elsewhere(f, pick):
                # "clear the black table; the book can go on the shelf or the wooden table":
                # a thing rests on one thing at a time, so where it goes says it is off
                rejected.append((str(f), f"the later {pick} puts its thing elsewhere"))
                continue
            if _moves_away(space, f, pick):
                # "go to the coat stand, grab my jacket and come back to me": where the robot
                # goes last is where it ends up
                rejected.append((str(f), f"the later {pick} says where the robot ends up"))
                continue
            kept.append((f, q, who, alts))
        chosen = [*kept, (pick, req.quality, patient, others)]
    if not chosen:
        unknown = list(dict.fromkeys(m.text for m in reading.mentions if m.object is None))
        also = (
            f"; it also names {', '.join(repr(u) for u in unknown)}, which matches nothing "
            "the robot sees"
            if unknown
            else ""
        )  # "switch on the lamp": what the robot cannot find may be why
        return GoalReading(
            None,
            "",
            "no reading of the instruction can be reached: " + "; ".join(failures) + also,
            rejected=tuple(rejected),
            reading=reading,
        )
    found = _found_to_act(reading, domain)
    if found and any(str(f) not in found for f, _, _, _ in chosen):
        # "locate the book, then slot it into the shelf": finding it was the way to it
        rejected += [(f, "only finds the thing a later request acts on") for f in sorted(found)]
        chosen = [c for c in chosen if str(c[0]) not in found]
    if reading.exclusive:
        chosen = [(_exclusive(f), q, who, alts) for f, q, who, alts in chosen]
    goal = _conj([f for f, _, _, _ in chosen])
    score = sum(q for _, q, _, _ in chosen)
    candidates = _rank(goal, score, [(f, q) for f, q, _, _ in chosen], space, reading)
    return GoalReading(
        goal,
        str(goal),
        candidates=candidates,
        rejected=tuple(rejected),
        reading=reading,
        unmet=tuple(failures),
    )


#: Verbs that find a thing rather than look at it ("locate the book, then ...").
_FINDING = frozenset({"find", "locate", "spot"})
#: Words that make a look what is asked ("find the box with your camera").
_LOOKING = frozenset({"camera", "lens", "look", "eye", "eyes", "view", "sight", "photo"})


def _found_to_act(reading: Reading, domain: Domain) -> set[str]:
    """The looks (readings of the domain's segmentation predicate) that only find a thing a
    later request acts on: "locate the book (part A) … slot part A into the shelf", "find my
    jacket and bring it to me". A look said with the camera stays asked for."""
    seen = {n for n, r in domain.roles.items() if r.mechanism == "segmentation"}
    out: set[str] = set()
    for k, r in enumerate(reading.requests):
        first = r.readings[0] if r.readings else ""
        if not any(first.startswith(f"({p} ") for p in seen) or r.clause >= len(reading.clauses):
            continue
        words = reading.clauses[r.clause].words
        if not words or words[0] not in _FINDING or set(words) & _LOOKING:
            continue
        thing = dict(r.binding).get(PATIENT)
        later = [
            o
            for o in reading.requests[k + 1 :]
            if thing
            and dict(o.binding).get(PATIENT) == thing
            and o.readings
            and not o.phrase.startswith("not:")
            and not any(o.readings[0].startswith(f"({p} ") for p in seen)
        ]
        if later:
            out.add(first)
    return out


def _exclusive(f: Formula) -> Formula:
    """A choice of literals made exclusive ("the drawer or the door, not both": one of them
    and not the others); anything else as it is."""
    if not isinstance(f, Or) or not all(
        isinstance(x, Atom) or (isinstance(x, Not) and isinstance(x.arg, Atom)) for x in f.args
    ):
        return f
    return Or(tuple(And((a, *(_negate(b) for b in f.args if b is not a))) for a in f.args))


def _now_atoms(text: str, combo: Sequence[str]) -> list[str]:
    """The atoms of ``text`` that hold a ``?now`` variable, with the variables (in sorted
    order) replaced by ``combo``."""
    names = sorted(set(re.findall(r"\?(" + NOW + r"[a-z0-9_]*)", text)))
    out = []
    for atom in re.findall(r"\([^()]*\?" + NOW + r"[^()]*\)", text):
        for var, obj in zip(names, combo, strict=True):
            atom = re.sub(r"\?" + var + r"\b", obj, atom)
        out.append(atom)
    return out


def _relocates(f: Formula, g: Formula, who: str) -> bool:
    """``f`` only ends relations of ``who`` to other things ("off the stand") and ``g`` gives
    ``who`` a new one ("on the table"): where it ends up says all."""
    ends = _literals(f)
    if not ends or not all(
        isinstance(x, Not)
        and isinstance(x.arg, Atom)
        and x.arg.args[:1] == (who,)
        and len(x.arg.args) == 2
        for x in ends
    ):
        return False
    return any(isinstance(x, Atom) and len(x.args) == 2 and x.args[0] == who for x in _literals(g))


def _denies_more(f: Formula, g: Formula) -> bool:
    """``f`` and ``g`` each deny a relation of one thing with the same predicate, to other
    places ("not on the shelf", "not on the wooden table either")."""
    if not (isinstance(f, Not) and isinstance(g, Not)):
        return False
    a, b = f.arg, g.arg
    return (
        isinstance(a, Atom)
        and isinstance(b, Atom)
        and a.predicate == b.predicate
        and len(a.args) == len(b.args) == 2
        and a.args[0] == b.args[0]
        and a.args[1] != b.args[1]
    )


def _lets_go(f: Formula, grip: set[str]) -> bool:
    """``f`` is "(not (holding X))", ``grip`` the predicates the gripper senses: put it
    down."""
    return isinstance(f, Not) and isinstance(f.arg, Atom) and f.arg.predicate in grip


def _placed_elsewhere(f: Formula, g: Formula) -> bool:
    """Every literal of ``f`` ends a relation of a thing to another ("not on the black
    table") and every way of making ``g`` true gives that thing a relation to something else
    (a placement, or one placement in each alternative)."""
    ends = _literals(f)
    if not ends or not all(
        isinstance(x, Not) and isinstance(x.arg, Atom) and len(x.arg.args) == 2 for x in ends
    ):
        return False
    ways = list(g.args) if isinstance(g, Or) else [g]
    for x in ends:
        who, where = x.arg.args
        for way in ways:
            if not any(
                isinstance(a, Atom) and len(a.args) == 2 and a.args[0] == who and a.args[1] != where
                for a in _literals(way)
            ):
                return False
    return True


def _moves_away(space: GoalSpace, f: Formula, g: Formula) -> bool:
    """Every literal of ``f`` is a positive atom of a one-argument predicate that ``g`` also
    asks for about another object, and the actions that make ``g``'s atom true can end
    ``f``'s: a place the robot leaves ("go to the coat stand, grab my jacket and come back to
    me": where it goes last is where it ends up)."""
    later = [x for x in _literals(g) if isinstance(x, Atom) and len(x.args) == 1]
    for a in _literals(f):
        if not isinstance(a, Atom) or len(a.args) != 1:
            return False
        if not any(b.predicate == a.predicate and b != a and space.may_end(b, a) for b in later):
            return False
    return True


def _clash(space: GoalSpace, f: Formula, g: Formula) -> bool:
    """Some literal of ``f`` and some literal of ``g`` cannot hold together."""
    return any(space.mutex(a, b) for a in _literals(f) for b in _literals(g))


def _rank(
    goal: Formula,
    score: float,
    chosen: Sequence[tuple[Formula, float]],
    space: GoalSpace,
    reading: Reading,
) -> tuple[tuple[str, float], ...]:
    """The chosen goal and the goal space's other candidates with their scores: a candidate
    scores the qualities of the requests it satisfies minus one for each literal no request
    asked for. The space: every type-correct literal over the mentioned objects that some
    action can change (atoms not true now, negations of atoms true now) and the parts of the
    chosen goal alone."""
    scored: dict[str, float] = {str(goal): score}
    asked = {str(f): q for f, q in chosen}
    for f, q in chosen:
        scored.setdefault(str(f), q - 0.0)
    names = set(reading.objects)
    for atom in _changeable(space, names):
        lit: Formula = Not(atom) if atom in space.state.atoms else atom
        key = str(lit)
        if key not in scored:
            scored[key] = asked.get(key, 0.0) - 1.0
    return tuple(sorted(scored.items(), key=lambda kv: -kv[1]))


def _changeable(space: GoalSpace, names: set[str]) -> list[Atom]:
    from ialp.pddl.semantics import semantics_for

    sem = semantics_for(space.domain, tuple(sorted(set(space.objects))))
    out: dict[Atom, None] = {}
    for a in sem.ground_actions:
        for eff in sem.info(a).effects:
            atom = eff.literal.atom
            changes = eff.literal.positive != (atom in space.state.atoms)
            if atom.args and set(atom.args) <= names and changes:
                out.setdefault(atom)
    return sorted(out)
