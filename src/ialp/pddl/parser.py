"""A PDDL parser for the fragment a robotics domain is likely to use.

Supported: ``:strips :typing :negative-preconditions :disjunctive-preconditions :equality
:existential-preconditions :universal-preconditions :quantified-preconditions
:conditional-effects :adl``, constants, ``imply``. Numeric fluents, durative actions and
derived predicates are rejected with a clear error when a domain *uses* them. Every error
names the file (or source label), the line, what was found and what is accepted.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from pathlib import Path

from ialp.errors import DomainError, ParseError
from ialp.pddl.logic import (
    TRUE,
    And,
    Atom,
    EffectItem,
    Equals,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Param,
    When,
    is_variable,
)
from ialp.pddl.model import ROOT_TYPE, ActionSchema, Domain, Problem, State, TypedObject

__all__ = [
    "SList",
    "Sym",
    "load_domain",
    "load_problem",
    "parse_domain",
    "parse_formula",
    "parse_problem",
    "parse_sexpr",
]

log = logging.getLogger(__name__)

KNOWN_REQUIREMENTS = {
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
    ":adl",
    ":action-costs",
    # recognised but unsupported when used:
    ":fluents",
    ":numeric-fluents",
    ":object-fluents",
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":timed-initial-literals",
    ":derived-predicates",
    ":preferences",
    ":constraints",
}


class Sym(str):
    """A symbol with the line it was read from."""

    line: int

    def __new__(cls, text: str, line: int) -> Sym:
        obj = super().__new__(cls, text)
        obj.line = line
        return obj


class SList(list):
    """A parenthesised list with the line it starts on."""

    def __init__(self, items: Sequence[object] = (), line: int = 0):
        super().__init__(items)
        self.line = line


def _tokens(text: str, source: str) -> Iterator[tuple[str, int]]:
    line = 1
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c.isspace():
            i += 1
        elif c == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif c in "()":
            yield c, line
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "();":
                j += 1
            yield text[i:j], line
            i = j


def parse_sexpr(text: str, source: str = "<text>") -> list[SList | Sym]:
    """Parse text into nested lists of lower-cased symbols (PDDL is case-insensitive)."""
    stack: list[SList] = [SList(line=1)]
    for tok, line in _tokens(text, source):
        if tok == "(":
            stack.append(SList(line=line))
        elif tok == ")":
            if len(stack) == 1:
                raise ParseError("unbalanced ')'", source=source, line=line)
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(Sym(tok.lower(), line))
    if len(stack) != 1:
        raise ParseError(
            f"{len(stack) - 1} unclosed '(' (the last one opened here)",
            source=source,
            line=stack[-1].line,
        )
    return list(stack[0])


def _line(node: object) -> int | None:
    return getattr(node, "line", None)


def _err(msg: str, node: object, source: str) -> ParseError:
    return ParseError(msg, source=source, line=_line(node))


def _typed_list(items: Sequence[object], source: str, what: str) -> list[tuple[Sym, str]]:
    """``a b - t c - u d`` -> [(a, t), (b, t), (c, u), (d, object)]."""
    out: list[tuple[Sym, str]] = []
    pending: list[Sym] = []
    i = 0
    while i < len(items):
        item = items[i]
        if not isinstance(item, Sym):
            raise _err(f"expected a name in the {what} list, found a list", item, source)
        if item == "-":
            if i + 1 >= len(items) or not isinstance(items[i + 1], Sym):
                raise _err(f"'-' must be followed by a type name in the {what} list", item, source)
            if not pending:
                raise _err(f"'-' with no names before it in the {what} list", item, source)
            t = items[i + 1]
            if isinstance(t, Sym) and t == "(either":
                raise _err("'either' types are not supported", item, source)
            out.extend((p, str(t)) for p in pending)
            pending = []
            i += 2
            continue
        pending.append(item)
        i += 1
    out.extend((p, ROOT_TYPE) for p in pending)
    return out


class _DomainBuilder:
    def __init__(self, source: str):
        self.source = source
        self.name = ""
        self.requirements: list[str] = []
        self.types: dict[str, str] = {}
        self.constants: list[TypedObject] = []
        self.predicates: dict[str, tuple[Param, ...]] = {}
        self.actions: dict[str, ActionSchema] = {}
        self.used: set[str] = set()

    def err(self, msg: str, node: object) -> ParseError:
        return _err(msg, node, self.source)

    # --- sections ---
    def requirements_section(self, body: Sequence[object]) -> None:
        for r in body:
            if not isinstance(r, Sym) or r not in KNOWN_REQUIREMENTS:
                raise self.err(
                    f"unknown requirement {r!s}; accepted: {', '.join(sorted(KNOWN_REQUIREMENTS))}",
                    r,
                )
            self.requirements.append(str(r))

    def types_section(self, body: Sequence[object]) -> None:
        for name, parent in _typed_list(body, self.source, ":types"):
            if name == ROOT_TYPE:
                continue
            if name in self.types and self.types[name] != parent:
                raise self.err(f"type {name} is declared twice with different parents", name)
            self.types[str(name)] = parent
        for parent in list(self.types.values()):
            if parent != ROOT_TYPE and parent not in self.types:
                self.types[parent] = ROOT_TYPE  # parents may be declared implicitly
        # cycles
        for t in self.types:
            seen = {t}
            cur = t
            while cur != ROOT_TYPE:
                cur = self.types.get(cur, ROOT_TYPE)
                if cur in seen:
                    raise DomainError(f"{self.source}: the type hierarchy has a cycle at {t!r}")
                seen.add(cur)

    def check_type(self, t: str, node: object) -> str:
        if t != ROOT_TYPE and t not in self.types:
            known = [ROOT_TYPE, *self.types]
            raise self.err(f"unknown type {t!r}{_dym(t, known)}", node)
        return t

    def constants_section(self, body: Sequence[object]) -> None:
        for name, t in _typed_list(body, self.source, ":constants"):
            self.constants.append(TypedObject(str(name), self.check_type(t, name)))

    def predicates_section(self, body: Sequence[object]) -> None:
        for decl in body:
            if not isinstance(decl, SList) or not decl or not isinstance(decl[0], Sym):
                raise self.err(
                    "each predicate must be declared as (name ?arg - type ...); found "
                    + _show(decl),
                    decl,
                )
            name = decl[0]
            if name.startswith(":"):
                raise self.err(f"unexpected {name} inside :predicates (nested section?)", name)
            if name in self.predicates:
                raise self.err(f"predicate {name} is declared twice", name)
            params = []
            for var, t in _typed_list(decl[1:], self.source, f"predicate {name}"):
                if not is_variable(var):
                    raise self.err(f"predicate {name}: argument {var} must start with '?'", var)
                params.append(Param(str(var), self.check_type(t, var)))
            self.predicates[str(name)] = tuple(params)

    def params(self, node: object, what: str) -> tuple[Param, ...]:
        if not isinstance(node, SList):
            raise self.err(f"{what}: expected a parameter list in parentheses", node)
        out = []
        seen = set()
        for var, t in _typed_list(node, self.source, what):
            if not is_variable(var):
                raise self.err(f"{what}: parameter {var} must start with '?'", var)
            if var in seen:
                raise self.err(f"{what}: parameter {var} is declared twice", var)
            seen.add(var)
            out.append(Param(str(var), self.check_type(t, var)))
        return tuple(out)

    def action_section(self, body: Sequence[object], head: object) -> None:
        if not body or not isinstance(body[0], Sym):
            raise self.err("(:action NAME ...) needs a name", head)
        name = str(body[0])
        if name in self.actions:
            raise self.err(f"action {name} is defined twice", body[0])
        fields: dict[str, object] = {}
        i = 1
        while i < len(body):
            key = body[i]
            if not isinstance(key, Sym) or key not in (":parameters", ":precondition", ":effect"):
                raise self.err(
                    f"action {name}: unexpected {_show(key)}; "
                    "accepted: :parameters, :precondition, :effect",
                    key,
                )
            if i + 1 >= len(body):
                raise self.err(f"action {name}: {key} has no value", key)
            fields[str(key)] = body[i + 1]
            i += 2
        params = self.params(fields.get(":parameters", SList()), f"action {name}")
        scope = {p.name: p.type for p in params}
        ctx = _Ctx(self, scope, f"action {name}")
        pre = fields.get(":precondition")
        precondition = TRUE if pre is None or pre == [] else ctx.formula(pre)
        eff = fields.get(":effect")
        effects: tuple[EffectItem, ...] = () if eff is None or eff == [] else ctx.effects(eff)
        self.actions[name] = ActionSchema(name, params, precondition, effects)

    def build(self, text: str) -> Domain:
        reqs = set(self.requirements)
        if ":adl" in reqs:
            reqs |= {
                ":strips",
                ":typing",
                ":negative-preconditions",
                ":disjunctive-preconditions",
                ":equality",
                ":quantified-preconditions",
                ":conditional-effects",
            }
        if ":quantified-preconditions" in reqs:
            reqs |= {":existential-preconditions", ":universal-preconditions"}
        for feature in sorted(self.used - reqs):
            log.warning("%s: the domain uses %s but does not declare it", self.source, feature)
        return Domain(
            name=self.name,
            requirements=tuple(self.requirements),
            types=dict(self.types),
            constants=tuple(self.constants),
            predicates=dict(self.predicates),
            actions=dict(self.actions),
            source=self.source,
            text=text,
        )


def _show(node: object) -> str:
    if isinstance(node, list):
        return "(" + " ".join(_show(x) for x in node) + ")"
    return str(node)


def _dym(name: str, known: Sequence[str]) -> str:
    from ialp.errors import did_you_mean

    return did_you_mean(name, known)


class _Ctx:
    """Parses formulas and effects with a variable scope (name -> type)."""

    def __init__(
        self,
        b: _DomainBuilder,
        scope: dict[str, str],
        what: str,
        objects: dict[str, str] | None = None,
    ):
        self.b = b
        self.scope = scope
        self.what = what
        self.objects = objects  # for problems: name -> type; None means domain constants only

    def err(self, msg: str, node: object) -> ParseError:
        return self.b.err(f"{self.what}: {msg}", node)

    def term_type(self, term: Sym) -> str:
        if is_variable(term):
            if term not in self.scope:
                known = sorted(self.scope)
                raise self.err(
                    f"variable {term} is not declared"
                    + (f"; declared: {', '.join(known)}" if known else ""),
                    term,
                )
            return self.scope[term]
        consts = {c.name: c.type for c in self.b.constants}
        if self.objects is not None:
            consts.update(self.objects)
        if term not in consts:
            raise self.err(f"unknown object {term!r}{_dym(term, list(consts))}", term)
        return consts[term]

    def atom(self, node: SList) -> Atom:
        name = node[0]
        if not isinstance(name, Sym):
            raise self.err(f"expected a predicate name, found {_show(name)}", node)
        if name not in self.b.predicates:
            raise self.err(f"unknown predicate {name!r}{_dym(name, list(self.b.predicates))}", name)
        params = self.b.predicates[name]
        args = node[1:]
        if len(args) != len(params):
            sig = " ".join(str(p) for p in params)
            raise self.err(
                f"predicate {name} takes {len(params)} argument(s) ({sig}), got {len(args)}", node
            )
        out = []
        for a, p in zip(args, params, strict=True):
            if not isinstance(a, Sym):
                raise self.err(f"argument of {name} must be a name, found {_show(a)}", a)
            t = self.term_type(a)
            if not _is_sub(self.b, t, p.type):
                raise self.err(
                    f"{a} is of type {t} but predicate {name} needs type {p.type} for {p.name}", a
                )
            out.append(str(a))
        return Atom(str(name), tuple(out))

    def formula(self, node: object) -> Formula:
        if not isinstance(node, SList):
            raise self.err(f"expected a formula in parentheses, found {_show(node)}", node)
        if not node:
            return TRUE
        head = node[0]
        if head == "and":
            return And(tuple(self.formula(x) for x in node[1:]))
        if head == "or":
            self.b.used.add(":disjunctive-preconditions")
            return Or(tuple(self.formula(x) for x in node[1:]))
        if head == "not":
            if len(node) != 2:
                raise self.err("(not ...) takes exactly one formula", node)
            inner = node[1]
            if isinstance(inner, SList) and inner and inner[0] not in ("=",):
                self.b.used.add(":negative-preconditions")
            return Not(self.formula(inner))
        if head == "imply":
            if len(node) != 3:
                raise self.err("(imply A B) takes exactly two formulas", node)
            self.b.used.add(":disjunctive-preconditions")
            return Imply(self.formula(node[1]), self.formula(node[2]))
        if head in ("forall", "exists"):
            if len(node) != 3:
                raise self.err(
                    f"({head} (?x - type) FORMULA) takes a variable list and a formula", node
                )
            req = ":universal-preconditions" if head == "forall" else ":existential-preconditions"
            self.b.used.add(req)
            params = self.b.params(node[1], f"{self.what} {head}")
            inner = _Ctx(
                self.b, {**self.scope, **{p.name: p.type for p in params}}, self.what, self.objects
            )
            body = inner.formula(node[2])
            return (Forall if head == "forall" else Exists)(params, body)
        if head == "=":
            if len(node) != 3 or not all(isinstance(x, Sym) for x in node[1:]):
                raise self.err("(= a b) takes exactly two terms", node)
            self.b.used.add(":equality")
            self.term_type(node[1])
            self.term_type(node[2])
            return Equals(str(node[1]), str(node[2]))
        if isinstance(head, Sym) and head in ("when", "increase", "decrease", "assign"):
            raise self.err(f"({head} ...) is an effect, not a formula", node)
        return self.atom(node)

    def effects(self, node: object) -> tuple[EffectItem, ...]:
        if not isinstance(node, SList):
            raise self.err(f"expected an effect in parentheses, found {_show(node)}", node)
        if not node:
            return ()
        head = node[0]
        if head == "and":
            out: list[EffectItem] = []
            for x in node[1:]:
                out.extend(self.effects(x))
            return tuple(out)
        if head == "not":
            if len(node) != 2 or not isinstance(node[1], SList):
                raise self.err("(not (atom)) in an effect takes exactly one atom", node)
            return (Literal(self.atom(node[1]), positive=False),)
        if head == "when":
            if len(node) != 3:
                raise self.err("(when CONDITION EFFECT) takes a condition and an effect", node)
            self.b.used.add(":conditional-effects")
            return (When(self.formula(node[1]), self.effects(node[2])),)
        if head == "forall":
            if len(node) != 3:
                raise self.err(
                    "(forall (?x - type) EFFECT) takes a variable list and an effect", node
                )
            self.b.used.add(":conditional-effects")
            params = self.b.params(node[1], f"{self.what} forall")
            inner = _Ctx(
                self.b, {**self.scope, **{p.name: p.type for p in params}}, self.what, self.objects
            )
            return (ForallEffect(params, inner.effects(node[2])),)
        if head in ("increase", "decrease", "assign", "scale-up", "scale-down"):
            if head == "increase" and len(node) == 3 and _show(node[1]) == "(total-cost)":
                return ()  # action costs are accepted and ignored: all actions cost 1
            raise self.err(f"numeric effect ({head} ...) is not supported", node)
        if head in ("or", "exists", "imply"):
            raise self.err(f"({head} ...) is not allowed in an effect", node)
        return (Literal(self.atom(node), positive=True),)


def _is_sub(b: _DomainBuilder, t: str, of: str) -> bool:
    if of == ROOT_TYPE:
        return True
    cur = t
    while True:
        if cur == of:
            return True
        if cur == ROOT_TYPE:
            return False
        cur = b.types.get(cur, ROOT_TYPE)


def _expect_define(forms: list, kind: str, source: str) -> SList:
    if len(forms) != 1 or not isinstance(forms[0], SList):
        raise ParseError(
            f"expected exactly one (define ({kind} NAME) ...) form, "
            f"found {len(forms)} top-level items",
            source=source,
            line=_line(forms[1]) if len(forms) > 1 else 1,
        )
    top = forms[0]
    if not top or top[0] != "define":
        raise ParseError(f"expected (define ({kind} NAME) ...)", source=source, line=top.line)
    if len(top) < 2 or not isinstance(top[1], SList) or len(top[1]) != 2 or top[1][0] != kind:
        got = _show(top[1]) if len(top) > 1 else "nothing"
        raise ParseError(
            f"expected ({kind} NAME) after define, found {got}", source=source, line=top.line
        )
    return top


def parse_domain(text: str, source: str = "<domain>") -> Domain:
    """Parse PDDL domain text into a :class:`Domain` (raises :class:`ParseError`)."""
    top = _expect_define(parse_sexpr(text, source), "domain", source)
    b = _DomainBuilder(source)
    b.name = str(top[1][1])
    order = {":requirements": 0, ":types": 1, ":constants": 2, ":predicates": 3}
    sections = [s for s in top[2:]]
    for s in sections:
        if not isinstance(s, SList) or not s or not isinstance(s[0], Sym):
            raise b.err(f"expected a section like (:predicates ...), found {_show(s)}", s)
    # sections are processed in dependency order, whatever order they are written in
    sections.sort(key=lambda s: order.get(str(s[0]), 9))
    for s in sections:
        key, body = str(s[0]), s[1:]
        if key == ":requirements":
            b.requirements_section(body)
        elif key == ":types":
            b.types_section(body)
        elif key == ":constants":
            b.constants_section(body)
        elif key == ":predicates":
            b.predicates_section(body)
        elif key == ":functions":
            if body and not (len(body) <= 2 and _show(body[0]) == "(total-cost)"):
                raise b.err("numeric :functions are not supported (only (total-cost))", s)
        elif key == ":action":
            b.action_section(body, s)
        elif key in (":durative-action", ":derived", ":process", ":event"):
            raise b.err(f"{key} is not supported; accepted: :action", s)
        else:
            raise b.err(
                f"unknown section {key}; accepted: :requirements, :types, :constants, "
                ":predicates, :functions, :action",
                s,
            )
    if not b.actions:
        log.warning("%s: the domain defines no actions", source)
    return b.build(text)


def parse_problem(text: str, domain: Domain, source: str = "<problem>") -> Problem:
    """Parse PDDL problem text against ``domain`` (objects, init and goal are type-checked)."""
    top = _expect_define(parse_sexpr(text, source), "problem", source)
    name = str(top[1][1])
    b = _DomainBuilder(source)
    b.types = dict(domain.types)
    b.constants = list(domain.constants)
    b.predicates = dict(domain.predicates)
    objects: dict[str, str] = {}
    init: list[Atom] = []
    goal: Formula = TRUE
    domain_name = domain.name
    for s in top[2:]:
        if not isinstance(s, SList) or not s or not isinstance(s[0], Sym):
            raise b.err(f"expected a section like (:init ...), found {_show(s)}", s)
        key, body = str(s[0]), s[1:]
        if key == ":domain":
            if len(body) != 1:
                raise b.err("(:domain NAME) takes one name", s)
            domain_name = str(body[0])
            if domain_name != domain.name:
                raise b.err(
                    f"problem is for domain {domain_name!r} but the domain is {domain.name!r}", s
                )
        elif key == ":objects":
            for obj, t in _typed_list(body, source, ":objects"):
                b.check_type(t, obj)
                if obj in objects and objects[obj] != t:
                    raise b.err(f"object {obj} is declared twice with different types", obj)
                objects[str(obj)] = t
        elif key == ":init":
            ctx = _Ctx(b, {}, ":init", objects)
            for fact in body:
                if isinstance(fact, SList) and fact and fact[0] == "=":
                    if _show(fact[1]) == "(total-cost)":
                        continue
                    raise b.err("numeric facts in :init are not supported", fact)
                if isinstance(fact, SList) and fact and fact[0] == "not":
                    continue  # closed world: negative facts are implied
                if not isinstance(fact, SList):
                    raise b.err(f"expected an atom in :init, found {_show(fact)}", fact)
                init.append(ctx.atom(fact))
        elif key == ":goal":
            if len(body) != 1:
                raise b.err("(:goal FORMULA) takes one formula", s)
            goal = _Ctx(b, {}, ":goal", objects).formula(body[0])
        elif key in (":metric", ":requirements"):
            continue
        else:
            raise b.err(
                f"unknown section {key}; accepted: :domain, :objects, :init, :goal, :metric", s
            )
    typed = tuple(TypedObject(n, t) for n, t in objects.items())
    return Problem(name, domain_name, typed, State.of(init), goal, source=source)


def parse_formula(
    text: str,
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    source: str = "<goal>",
    what: str = "goal",
) -> Formula:
    """Parse one formula (e.g. a goal) over ``objects``; several formulas mean their conjunction."""
    forms = parse_sexpr(text, source)
    if not forms:
        raise ParseError("empty formula", source=source)
    b = _DomainBuilder(source)
    b.types = dict(domain.types)
    b.constants = list(domain.constants)
    b.predicates = dict(domain.predicates)
    ctx = _Ctx(b, {}, what, {o.name: o.type for o in objects})
    parts = [ctx.formula(f) for f in forms]
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def load_domain(path: str | Path) -> Domain:
    """Read and parse a domain file, with the predicate roles of ``NAME.roles.toml`` beside
    it when there is one (:mod:`ialp.pddl.roles`)."""
    from ialp.pddl.roles import attach_roles, roles_path

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise DomainError(f"cannot read domain file {p}: {e.strerror or e}") from None
    return attach_roles(parse_domain(text, source=str(p)), roles_path(p))


def load_problem(path: str | Path, domain: Domain) -> Problem:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise DomainError(f"cannot read problem file {p}: {e.strerror or e}") from None
    return parse_problem(text, domain, source=str(p))
