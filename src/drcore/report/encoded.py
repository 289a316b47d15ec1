"""Reports for JSON: the dict reports' fields, in their order, as msgspec Structs, and their text.

:mod:`drcore.report.dicts` writes, for each combination of methods, the source of a function
that builds a report as dict literals. :func:`as_structs` takes that same source and turns each
dict literal into a call of a Struct class with the literal's keys as its fields, in order: the
report's layout stays written once (the table, through :mod:`drcore.report.dicts`), and a report
made this way encodes to the JSON of its dict, field for field. It is made, written and freed in
about two thirds of the dict's time (no hash table per object; bench/core.py measures both).
"""

from __future__ import annotations

import ast
from typing import Any

import msgspec

__all__ = ["AXES_FIELD", "as_structs", "encode"]

AXES_FIELD = "inertia_stability_axes"
"""The report's last field, there only for an aircraft whose inertias were given in body axes:
a report Struct has it unset (and left out of its JSON) until it is set."""

_ENCODER = msgspec.json.Encoder()


def encode(obj: Any) -> bytes:
    """JSON text of reports (Structs or dicts), lists and plain values.

    A float is written as the shortest text that reads back as the same float (an exponent
    without its sign when positive: ``1e16``, where orjson writes ``1e+16``); a NaN or an
    infinity, which a report never holds, as null.

    Examples
    --------
    >>> encode({"re": 0.5, "im": None, "ok": True})
    b'{"re":0.5,"im":null,"ok":true}'
    """
    return _ENCODER.encode(obj)


def as_structs(code: str, namespace: dict[str, Any]) -> ast.Module:
    """The function source ``code`` with each dict literal of constant string keys made a call
    of a Struct class (added to ``namespace``) of those fields in that order. The literal that
    the function returns also gets :data:`AXES_FIELD`, unset."""
    tree = ast.parse(code)
    classes: dict[tuple[str, ...], str] = {}
    returned = {id(node.value) for node in ast.walk(tree) if isinstance(node, ast.Return)}

    class Structs(ast.NodeTransformer):
        def visit_Dict(self, node: ast.Dict) -> ast.AST:
            top = id(node) in returned
            self.generic_visit(node)
            keys = [k.value for k in node.keys if isinstance(k, ast.Constant)]
            if len(keys) != len(node.keys) or not all(isinstance(k, str) for k in keys):
                return node
            shape: tuple[str, ...] = tuple(str(k) for k in keys)
            if top:
                shape = (*shape, AXES_FIELD)
            name = classes.get(shape)
            if name is None:
                name = classes[shape] = f"_Struct{len(classes)}"
                namespace[name] = _struct(name, shape[: len(keys)], top)
            return ast.Call(func=ast.Name(id=name, ctx=ast.Load()), args=node.values, keywords=[])

    out = ast.fix_missing_locations(Structs().visit(tree))
    assert isinstance(out, ast.Module)
    return out


def _struct(name: str, keys: tuple[str, ...], top: bool) -> type[msgspec.Struct]:
    # Fields named f0, f1, ... and renamed to the keys: a key need not be an identifier
    # ("class"). Not tracked by the cycle collector: a report holds no cycle.
    fields: list[Any] = [(f"f{j}", Any) for j in range(len(keys))]
    rename = {f"f{j}": key for j, key in enumerate(keys)}
    if top:
        fields.append((AXES_FIELD, Any, msgspec.UNSET))
    cls: type[msgspec.Struct] = msgspec.defstruct(name, fields, rename=rename, gc=False)
    return cls
