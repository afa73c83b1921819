"""Binding an expression to modules: :func:`describe` checks every binding and builds the
:class:`~acdm.description.types.RobotDescription`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence

from acdm.algebra.ast import Cross, Expr, Kind, Parallel, Serial, Term, iter_nodes
from acdm.catalog.types import Catalog, ModuleType, Pose
from acdm.description.closed_chain import check_closed_chain
from acdm.description.joins import check_joins
from acdm.description.names import NamedFrame, PartNames, check_names
from acdm.description.obstacles import Obstacle
from acdm.description.types import (
    Binding,
    BranchAnchors,
    Instance,
    RobotDescription,
    Units,
)
from acdm.errors import CatalogError, ModuleDataWarning, RobotFileError

__all__ = ["describe"]


def _warn_data(module_type: ModuleType, path: str, key_path: tuple[str, ...]) -> None:
    """Physically inconsistent data of a module database: the vendor's, used as given
    with a warning; an error when warnings of its kind are errors (strict)."""
    what = f"module type {module_type.name!r} has physically inconsistent data"
    try:
        warnings.warn(ModuleDataWarning(f"{path}: {'.'.join(key_path)}: {what}, used as "
                                        f"given: {module_type.defect} (--strict or "
                                        "strict=True refuses it)", module_type.name),
                      stacklevel=2)
    except ModuleDataWarning:
        raise RobotFileError(f"{what}: {module_type.defect} (strict)", path=path,
                             key_path=key_path) from None


def _resolve(term: Term, binding: Binding, catalog: Catalog, path: str) -> Instance:
    where = ("modules", term.name)
    module_type = None
    if binding.type is not None:
        try:
            module_type = catalog[binding.type]
        except CatalogError as exc:
            raise RobotFileError(exc.message, path=path, key_path=(*where, "type")) from None
    if module_type is None and binding.dh is None:
        raise RobotFileError(
            f"instance {term.name} needs a module 'type' (one of: {', '.join(catalog.names)}) "
            "or explicit 'dh' parameters", path=path, key_path=where)
    if module_type is not None and module_type.defect:
        _warn_data(module_type, path, (*where, "type"))
    kind = term.kind
    if module_type is not None and module_type.kind is Kind.N:
        _check_multi_joint(term, binding, module_type, path)
        return Instance(term=term, kind=Kind.N, module_type=module_type, dh=None)
    if kind is Kind.N:
        if module_type is not None:
            kind = module_type.kind
            if binding.kind is not None and binding.kind is not kind:
                raise RobotFileError(
                    f"instance {term.name} says kind {binding.kind.value} but its type "
                    f"{module_type.name} is kind {kind.value}", path=path,
                    key_path=(*where, "kind"))
        elif binding.kind is None:
            raise RobotFileError(
                f"generic instance {term.name} has no type; give its 'kind' (R, D or L)",
                path=path, key_path=where)
        else:
            kind = binding.kind
    else:
        if module_type is not None and module_type.kind is not kind:
            raise RobotFileError(
                f"{term.name} is a {_KIND_WORD[kind]} ({kind.value}) but type "
                f"{module_type.name} is a {_KIND_WORD[module_type.kind]} "
                f"({module_type.kind.value}); bind it to a {kind.value} type, e.g. "
                f"{_example(catalog, kind)}", path=path, key_path=(*where, "type"))
        if binding.kind is not None and binding.kind is not kind:
            raise RobotFileError(
                f"{term.name} is written as kind {kind.value} in the expression but its "
                f"binding says kind {binding.kind.value}", path=path, key_path=(*where, "kind"))
    if binding.dh is not None and term.surface is not None:
        raise RobotFileError(
            f"{term.name} has explicit 'dh' parameters, so its surface code "
            f"{term.surface} in the expression has no meaning; remove one of them",
            path=path, key_path=(*where, "dh"))
    if module_type is not None and binding.dh is None and term.surface is not None:
        try:
            module_type.surface(term.surface)
        except CatalogError as exc:
            raise RobotFileError(f"{term.name}_{term.surface}: {exc.message}", path=path,
                                 key_path=("expression",)) from None
    _check_limits(term, kind, binding, path)
    return Instance(term=term, kind=kind, module_type=module_type, dh=binding.dh,
                    range=binding.range, cone=binding.cone)


def _check_limits(term: Term, kind: Kind, binding: Binding, path: str) -> None:
    where = ("modules", term.name)
    if binding.range is not None:
        if kind not in (Kind.R, Kind.D):
            raise RobotFileError(f"{term.name} is a link; only joints (R, D) have a 'range'",
                                 path=path, key_path=(*where, "range"))
        if binding.range[0] > binding.range[1]:
            raise RobotFileError(f"{term.name}: range lower limit {binding.range[0]} is above "
                                 f"the upper limit {binding.range[1]}", path=path,
                                 key_path=(*where, "range"))
    if binding.cone is not None:
        if kind is not Kind.R:
            raise RobotFileError(f"{term.name}: a 'cone' limit belongs to the first rotary joint "
                                 "of a universal or spherical joint (R × R …)", path=path,
                                 key_path=(*where, "cone"))
        if not 0 < float(binding.cone.half_angle) <= math.pi:
            raise RobotFileError(f"{term.name}: the cone half-angle must be in (0, pi], got "
                                 f"{binding.cone.half_angle}", path=path,
                                 key_path=(*where, "cone"))
        if sum(float(v) ** 2 for v in binding.cone.axis) < 1e-18:
            raise RobotFileError(f"{term.name}: the cone axis must not be zero", path=path,
                                 key_path=(*where, "cone", "axis"))


_KIND_WORD = {Kind.R: "rotary joint", Kind.D: "displacement joint", Kind.L: "link",
              Kind.N: "generic module"}


def _check_multi_joint(term: Term, binding: Binding, module_type: ModuleType,
                       path: str) -> None:
    """A module with several joints is one term: a generic ``N`` term, no ``dh``."""
    where = ("modules", term.name)
    joints = module_type.dof
    if term.kind is not Kind.N:
        raise RobotFileError(
            f"{term.name} is a {_KIND_WORD[term.kind]} ({term.kind.value}) but type "
            f"{module_type.name} is one module with {joints} joints; write it as a "
            f"generic term, N{'' if term.position is None else term.position}, whose "
            f"{joints} joint variables are named "
            f"{', '.join(f'N{term.position}.{k}' for k in range(1, joints + 1))}",
            path=path, key_path=(*where, "type"))
    if binding.kind is not None:
        raise RobotFileError(
            f"{term.name}: type {module_type.name} has {joints} joints, so it has no single "
            f"kind; remove 'kind: {binding.kind.value}'", path=path, key_path=(*where, "kind"))
    if binding.dh is not None:
        raise RobotFileError(
            f"{term.name}: type {module_type.name} has {joints} joints; explicit 'dh' "
            "parameters describe one joint, so the module's own geometry is used: remove "
            "'dh'", path=path, key_path=(*where, "dh"))
    if term.surface is not None:
        try:
            module_type.surface(term.surface)
        except CatalogError as exc:
            raise RobotFileError(f"{term.name}_{term.surface}: {exc.message}", path=path,
                                 key_path=("expression",)) from None


def _example(catalog: Catalog, kind: Kind) -> str:
    names = [t.name for t in catalog if t.kind is kind]
    return ", ".join(names[:4]) if names else "(no such type in the catalog)"


def describe(
    name: str,
    expression: Expr,
    bindings: Mapping[str, Binding],
    catalog: Catalog,
    *,
    units: Units | None = None,
    base: Pose | None = None,
    tool: Pose | None = None,
    attachments: Mapping[str, int] | None = None,
    branches: Mapping[str, BranchAnchors] | None = None,
    actuated: tuple[str, ...] = (),
    platform_home: Pose | None = None,
    obstacles: tuple[Obstacle, ...] = (),
    platform_homes: Mapping[str, Pose] | None = None,
    path: str = "<mapping>",
    names: Mapping[str, PartNames] | None = None,
    frames: Sequence[NamedFrame] = (),
) -> RobotDescription:
    """Bind every instance of ``expression`` and check the bindings.

    Errors (:class:`~acdm.errors.RobotFileError`, with the key path): an instance
    with no binding, a binding the expression does not use, a kind mismatch (a D
    instance bound to an R type), an unknown type or surface code, a multi-DOF joint
    (``×``) whose generic operand turned out to be a link, an attachment that does not
    name the first instance of a branch or names a surface its carrier does not have.

    ``attachments`` maps the first instance of a branch of a sum (``B · (C1 + C2)``)
    to the surface code of B that the branch is mounted on (default: B's own code).
    ``branches``, ``actuated``, ``platform_home`` and ``platform_homes`` describe a
    closed chain; they are checked by
    :func:`acdm.description.closed_chain.check_closed_chain`. A ``cone`` limit must
    start a ``×`` group. ``names`` and ``frames`` (the exports' names, fixed frames) are
    checked by :func:`acdm.description.names.check_names`.
    """
    terms = expression.terms()
    term_names = [t.name for t in terms]
    missing = [n for n in term_names if n not in bindings]
    if missing:
        raise RobotFileError(
            f"instance(s) {', '.join(missing)} of the expression have no binding under "
            f"'modules'; add e.g. '{missing[0]}: {{type: ...}}'", path=path,
            key_path=("modules",))
    unused = [n for n in bindings if n not in term_names]
    if unused:
        raise RobotFileError(
            f"binding {unused[0]!r} is not an instance of the expression "
            f"(instances: {', '.join(term_names)})", path=path, key_path=("modules", unused[0]))
    instances = tuple(_resolve(t, bindings[t.name], catalog, path) for t in terms)
    by_name = {inst.name: inst for inst in instances}
    for node in iter_nodes(expression):
        if isinstance(node, Cross):
            for item in node.items:
                if isinstance(item, Term) and by_name[item.name].kind is Kind.L:
                    raise RobotFileError(
                        f"{item.name} is bound to a link, but it is an operand of '×' "
                        "(a multi-DOF joint is made of joints)", path=path,
                        key_path=("modules", item.name))
                if isinstance(item, Term) and by_name[item.name].dof > 1:
                    raise RobotFileError(
                        f"{item.name} is one module with several joints (type "
                        f"{by_name[item.name].module_type.name}), which already is a multi-DOF "  # type: ignore[union-attr]
                        "joint; it cannot be an operand of '×': join it with '·'",
                        path=path, key_path=("modules", item.name))
    attach = dict(attachments or {})
    _check_attachments(expression, by_name, attach, path)
    check_joins(expression, by_name, attach, path)
    from acdm.algebra.structure import closes_loops

    multi = [inst.name for inst in instances if inst.dof > 1]
    ranged = [name for name in multi if by_name[name].range is not None]
    if ranged:
        raise RobotFileError(
            f"{ranged[0]} is a module with several joints; a robot file's 'range' sets the "
            "range of a single joint (the module type gives each of its joints' ranges)",
            path=path, key_path=("modules", ranged[0], "range"))
    if multi and closes_loops(expression):
        raise RobotFileError(
            f"{multi[0]} is a module with several joints; closed chains of such modules "
            "are not supported (write its joints as single-joint modules)", path=path,
            key_path=("modules", multi[0]))

    _check_cones(expression, by_name, path)
    check_names(names or {}, frames, {i.name: i.dof for i in instances}, path)
    anchors = dict(branches or {})
    homes = dict(platform_homes or {})
    check_closed_chain(expression, by_name, anchors, actuated, platform_home, attach, path,
                       homes)
    return RobotDescription(name=name, expression=expression, instances=instances,
                            units=units or Units(), base=base, tool=tool,
                            attachments=tuple(sorted(attach.items())), catalog=catalog,
                            branches=tuple(anchors[k] for k in sorted(anchors)),
                            actuated=tuple(actuated), platform_home=platform_home,
                            obstacles=tuple(o.in_length_unit((units or Units()).length)
                                            for o in obstacles),
                            platform_homes=tuple(sorted(homes.items())),
                            names=tuple((n, p) for n, p in (names or {}).items()
                                        if p != PartNames()),
                            frames=tuple(frames))


def _check_cones(expression: Expr, by_name: Mapping[str, Instance], path: str) -> None:
    firsts = {node.items[0].terms()[0].name for node in iter_nodes(expression)
              if isinstance(node, Cross)}
    for inst in by_name.values():
        if inst.cone is not None and inst.name not in firsts:
            raise RobotFileError(
                f"{inst.name} has a 'cone' limit but does not start a universal or spherical "
                f"joint (a × group such as {inst.name} × R…); give the range of a single joint "
                "with 'range'", path=path, key_path=("modules", inst.name, "cone"))


def _check_attachments(expression: Expr, by_name: Mapping[str, Instance],
                       attach: Mapping[str, int], path: str) -> None:
    carriers: dict[str, Instance | None] = {}  # first instance of a branch -> carrier
    if isinstance(expression, Parallel):
        carriers.update({b.terms()[0].name: None for b in expression.items})
    for node in iter_nodes(expression):
        if not isinstance(node, Serial):
            continue
        for k, item in enumerate(node.items):  # a tree's sum, or a closed sum
            if isinstance(item, Parallel):
                before = by_name[node.items[k - 1].terms()[-1].name] if k else None
                carriers.update({b.terms()[0].name: before for b in item.items})
    for name, code in attach.items():
        where = ("attach", name)
        if name not in carriers:
            valid = ", ".join(carriers) or "none (the expression has no sum)"
            raise RobotFileError(
                f"{name!r} does not start a branch of a sum; instances that do: {valid}",
                path=path, key_path=where)
        carrier = carriers[name]
        if carrier is None or carrier.module_type is None or carrier.dh is not None:
            mount = ("the base" if carrier is None
                     else f"{carrier.name}, which has no catalog geometry")
            raise RobotFileError(
                f"branch {name} is mounted on {mount}; only a module with catalog surfaces "
                "can carry branches on chosen surfaces", path=path, key_path=where)
        try:
            carrier.module_type.surface(code)
        except CatalogError as exc:
            raise RobotFileError(exc.message, path=path, key_path=where) from None
