"""YAML and JSON text parsed safely: only plain data (``yaml`` safe loading, the C loader when
libyaml is installed), duplicate keys refused, recursive aliases refused, and the limits of
:mod:`dpdesign.core.limits` on nesting depth and on the number of values with every alias
expanded, checked on the parsed node graph before anything is built (an alias bomb never
expands in memory)."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import yaml

from dpdesign.core.limits import MAX_DEPTH, MAX_NODES

if TYPE_CHECKING:   # one base class for the type checker; CSafeLoader has SafeLoader's interface
    _BASE_LOADER = yaml.SafeLoader
else:
    _BASE_LOADER = yaml.CSafeLoader if yaml.__with_libyaml__ else yaml.SafeLoader
_MERGE = "tag:yaml.org,2002:merge"


class DocumentLimitError(ValueError):
    """A document refused for its structure: what was expected and what was found."""

    def __init__(self, expected: str, found: str):
        super().__init__(f"expected {expected}; found {found}")
        self.expected, self.found = expected, found


class DuplicateKeyError(yaml.constructor.ConstructorError):
    """A key given twice in one mapping."""


class _Loader(_BASE_LOADER):
    """Safe loading that refuses a key given twice in one mapping (YAML keeps the last one
    silently: a second ``Omega_rad_s`` would win unnoticed)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == _MERGE:
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    duplicate = key in seen
                except TypeError:   # an unhashable key: the base constructor refuses it
                    break
                if duplicate:
                    raise DuplicateKeyError("while constructing a mapping", node.start_mark,
                                            f"duplicate key {key!r}", key_node.start_mark)
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _children(node) -> list:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def check_graph(root) -> None:
    """Refuse a node graph deeper than MAX_DEPTH, with more than MAX_NODES values once every
    alias is expanded, or with an alias inside its own anchor (iterative: no recursion)."""
    size: dict[int, int] = {}
    height: dict[int, int] = {}
    state: dict[int, int] = {}          # 1: on the current path, 2: done
    stack = [(root, False)]
    while stack:
        node, post = stack.pop()
        nid = id(node)
        if post:
            kids = _children(node)
            size[nid] = 1 + sum(size[id(c)] for c in kids)
            height[nid] = 1 + max((height[id(c)] for c in kids), default=0)
            if height[nid] > MAX_DEPTH:
                raise DocumentLimitError(f"a document nested at most {MAX_DEPTH} levels deep",
                                         f"more than {MAX_DEPTH} levels")
            if size[nid] > MAX_NODES:
                raise DocumentLimitError(f"at most {MAX_NODES} values with every alias expanded",
                                         f"more than {MAX_NODES} (an alias bomb?)")
            state[nid] = 2
            continue
        if state.get(nid) == 2:
            continue
        if state.get(nid) == 1:
            raise DocumentLimitError("aliases that do not refer to their own anchor", "a recursive alias")
        state[nid] = 1
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node))


def safe_yaml(text: str) -> Any:
    """The plain data of one YAML document (None for an empty one); yaml.YAMLError for a syntax
    error or a duplicate key, DocumentLimitError for a document beyond the limits."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        check_graph(node)
        return loader.construct_document(node)
    except RecursionError:   # the pure-Python parser, on nesting far beyond MAX_DEPTH
        raise DocumentLimitError(f"a document nested at most {MAX_DEPTH} levels deep", "far deeper") from None
    finally:
        loader.dispose()


def _json_depth(obj: Any) -> int:
    depth, stack = 0, [(obj, 1)]
    while stack:
        o, d = stack.pop()
        if isinstance(o, (dict, list)):
            depth = max(depth, d)
            if d > MAX_DEPTH:
                break
            stack.extend((v, d + 1) for v in (o.values() if isinstance(o, dict) else o))
    return depth


def safe_json(text: str) -> Any:
    """The data of a JSON document; ValueError for invalid JSON, DocumentLimitError beyond the
    nesting limit (Python's parser would otherwise stop with a RecursionError)."""
    try:
        data = json.loads(text)
    except RecursionError:
        raise DocumentLimitError(f"a document nested at most {MAX_DEPTH} levels deep", "far deeper") from None
    if _json_depth(data) > MAX_DEPTH:
        raise DocumentLimitError(f"a document nested at most {MAX_DEPTH} levels deep",
                                 f"more than {MAX_DEPTH} levels")
    return data
