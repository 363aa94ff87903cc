"""Turn user files into Python data, with errors a user can act on.

Everything a user can get wrong in a YAML file (a missing file, malformed YAML, a
key typo, a wrong value) becomes a :class:`ConfigError` whose lines read
``file:line:col: field.path: message``. YAML goes through a guarded SafeLoader:
plain data only, one document, bounded nesting and alias expansion, so a hostile
or broken file fails fast. No typer, rich or matplotlib here; the CLI prints.
"""

from __future__ import annotations

import os
import reprlib
import stat
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias

import yaml
from yaml.composer import Composer
from yaml.events import StreamEndEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from gsscli.errors import ConfigError

__all__ = ["ConfigError", "FieldPath", "NodeIndex", "Position", "load_yaml", "short_repr", "shown"]

FieldPath: TypeAlias = tuple[str | int, ...]
Position: TypeAlias = tuple[int, int]

MAX_DEPTH = 64  # nesting of lists/mappings; far above any real config
MAX_ALIAS_NODES = 100_000  # values aliases may expand to, in total ("billion laughs")

_TAG = "tag:yaml.org,2002:"
# Plain scalars only: !!binary, !!set, !!omap and every !!python/* tag are refused.
_SCALAR_TAGS = frozenset(_TAG + t for t in ("null", "bool", "int", "float", "str", "timestamp"))
short_repr = reprlib.Repr()  # bounded, so a huge input cannot make a huge message
short_repr.maxstring = short_repr.maxother = 60
short_repr.maxlist = short_repr.maxdict = 5
MAX_SHOWN_CHARS = 60


def shown(value: Any) -> str:
    """Return a bounded repr of a user's value for an error message (at most 60 characters)."""
    text = short_repr.repr(value)
    return text if len(text) <= MAX_SHOWN_CHARS else text[: MAX_SHOWN_CHARS - 3] + "..."


class NodeIndex:
    """Where values (and the keys naming them) start in a YAML file, 1-based (line, col).

    A path is a tuple of mapping keys (str) and list indices (int); ``()`` is the
    whole document.
    """

    __slots__ = ("_keys", "_values")

    def __init__(self, values: dict[FieldPath, Position] | None = None,
                 keys: dict[FieldPath, Position] | None = None) -> None:
        self._values = values or {}
        self._keys = keys or {}

    def locate(self, path: Sequence[str | int]) -> Position | None:
        """Return where the value at ``path`` starts, or None."""
        return self._values.get(tuple(path))

    def locate_key(self, path: Sequence[str | int]) -> Position | None:
        """Return where the mapping key that is the last item of ``path`` starts, or None."""
        return self._keys.get(tuple(path))

    def nearest(self, path: Sequence[str | int]) -> Position | None:
        """Return where the value at the deepest indexed prefix of ``path`` starts."""
        path = tuple(path)
        for end in range(len(path), -1, -1):
            if (pos := self._values.get(path[:end])) is not None:
                return pos
        return None

    def __len__(self) -> int:
        return len(self._values)


def _pos(mark: Any) -> Position:
    return (mark.line + 1, mark.column + 1)


def _tag_name(tag: str) -> str:
    return "!!" + tag.removeprefix(_TAG) if tag.startswith(_TAG) else tag


if TYPE_CHECKING or not getattr(yaml, "__with_libyaml__", False):
    _Base = yaml.SafeLoader
else:
    class _Base(Composer, yaml.CSafeLoader):
        """Use libyaml's parser under PyYAML's Python composer.

        It is about 4x faster than the pure-Python SafeLoader, and the composer stays
        overridable.
        """

        def __init__(self, stream: str) -> None:
            yaml.CSafeLoader.__init__(self, stream)
            Composer.__init__(self)


class _GuardedLoader(_Base):
    """A SafeLoader composing one document under limits.

    It then builds plain data and a :class:`NodeIndex` from the node graph.
    """

    def __init__(self, text: str, name: str) -> None:
        super().__init__(text)
        self._name, self._depth, self._expanded = name, 0, 0
        self._values: dict[FieldPath, Position] = {}
        self._keys: dict[FieldPath, Position] = {}
        self._seen: set[int] = set()  # nodes built once; meeting one again is an alias
        self._active: set[int] = set()  # collections being built, to catch cycles
        self._merging: set[int] = set()
        self._pairs_of: dict[int, dict[str, tuple[Node, Node]]] = {}

    def _fail(self, mark: Any, message: str) -> ConfigError:
        line, col = _pos(mark)
        return ConfigError(f"{self._name}:{line}:{col}: {message}", path=self._name)

    def compose_single(self) -> Node | None:
        """Compose the only document, or return None for an empty stream."""
        self.get_event()  # stream start
        if self.check_event(StreamEndEvent):
            return None
        node = self.compose_document()
        if not self.check_event(StreamEndEvent):
            raise self._fail(self.peek_event().start_mark,
                             "a second YAML document starts here; put everything in one")
        return node

    @contextmanager
    def _level(self) -> Iterator[None]:
        # The composer recurses once per level: stop long before Python would.
        # Guarding the collection composers, not compose_node, spares scalars.
        if self._depth >= MAX_DEPTH:
            raise self._fail(self.peek_event().start_mark, f"nested deeper than {MAX_DEPTH} levels")
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1

    def compose_sequence_node(self, anchor: Any) -> SequenceNode:
        with self._level():
            return super().compose_sequence_node(anchor)

    def compose_mapping_node(self, anchor: Any) -> MappingNode:
        with self._level():
            return super().compose_mapping_node(anchor)

    def build(self, root: Node) -> tuple[Any, NodeIndex]:
        """Construct plain data from ``root`` and index where each value starts."""
        return self._build(root, (), False), NodeIndex(self._values, self._keys)

    def _build(self, node: Node, path: FieldPath, via_alias: bool) -> Any:
        # Aliased values are copied, so the result is a tree callers may mutate;
        # every copied value counts against the expansion budget.
        via_alias = via_alias or id(node) in self._seen
        self._seen.add(id(node))
        if via_alias:
            self._expanded += 1
            if self._expanded > MAX_ALIAS_NODES:
                raise self._fail(node.start_mark, "aliases expand to more than "
                                 f"{MAX_ALIAS_NODES} values; refusing an alias bomb")
        self._values[path] = _pos(node.start_mark)
        if isinstance(node, ScalarNode):
            return self._scalar(node)
        if id(node) in self._active:
            raise self._fail(node.start_mark, "an alias refers to a value that contains it")
        if node.tag != _TAG + ("seq" if isinstance(node, SequenceNode) else "map"):
            raise self._unsupported(node)
        self._active.add(id(node))
        try:
            if isinstance(node, SequenceNode):
                return [self._build(item, (*path, i), via_alias)
                        for i, item in enumerate(node.value)]
            out: dict[str, Any] = {}
            for key, (key_node, value_node) in self._pairs(node).items():
                self._keys[(*path, key)] = _pos(key_node.start_mark)
                out[key] = self._build(value_node, (*path, key), via_alias)
            return out
        finally:
            self._active.discard(id(node))

    def _pairs(self, node: Node) -> dict[str, tuple[Node, Node]]:
        """Return a mapping's (key node, value node) by key, ``<<`` merges applied."""
        if (cached := self._pairs_of.get(id(node))) is not None:
            return cached  # a merge source reused many times is resolved once
        if not isinstance(node, MappingNode) or node.tag != _TAG + "map":
            raise self._fail(node.start_mark, "'<<' must merge a mapping or a list of mappings")
        if id(node) in self._merging:
            raise self._fail(node.start_mark, "a '<<' merge refers to itself")
        explicit: dict[str, tuple[Node, Node]] = {}
        merged: dict[str, tuple[Node, Node]] = {}
        self._merging.add(id(node))
        for key_node, value_node in node.value:
            if key_node.tag == _TAG + "merge":
                sources = value_node.value if isinstance(value_node, SequenceNode) else [value_node]
                for source in sources:
                    for key, pair in self._pairs(source).items():
                        merged.setdefault(key, pair)  # earlier sources win, as in YAML 1.1
                continue
            key = self._key(key_node)
            if key in explicit:
                first = explicit[key][0].start_mark.line + 1
                raise self._fail(key_node.start_mark,
                                 f"duplicate key {shown(key)} (first defined at line {first})")
            explicit[key] = (key_node, value_node)
        self._merging.discard(id(node))
        pairs = {k: v for k, v in merged.items() if k not in explicit} | explicit
        self._pairs_of[id(node)] = pairs
        return pairs

    def _key(self, node: Node) -> str:
        if not isinstance(node, ScalarNode):
            raise self._fail(node.start_mark, "mapping keys must be plain strings")
        key = self._scalar(node)
        if not isinstance(key, str):  # YAML 1.1 reads `yes`, `on`, `1`, `~` as non-strings
            raise self._fail(node.start_mark, f"key {shown(node.value)} is read as "
                             f"{type(key).__name__}, not a string; put it in quotes")
        return key

    def _scalar(self, node: ScalarNode) -> Any:
        if node.tag not in _SCALAR_TAGS:
            raise self._unsupported(node)
        try:
            return self.yaml_constructors[node.tag](self, node)
        except (ValueError, yaml.YAMLError):  # e.g. `!!int abc`, `2024-13-45`
            raise self._fail(node.start_mark,
                             f"cannot read {shown(node.value)} as {_tag_name(node.tag)}") from None

    def _unsupported(self, node: Node) -> ConfigError:
        return self._fail(node.start_mark, f"unsupported YAML tag {shown(_tag_name(node.tag))} "
                          "(only plain mappings, lists and scalars are allowed)")


_NOT_REGULAR = (
    (stat.S_ISDIR, "is a directory, not a file"),
    (stat.S_ISCHR, "is a character device, not a regular file"),
    (stat.S_ISBLK, "is a block device, not a regular file"),
    (stat.S_ISFIFO, "is a named pipe (FIFO), not a regular file"),
    (stat.S_ISSOCK, "is a socket, not a regular file"),
)


def _not_regular(mode: int) -> str | None:
    """Why a file of ``mode`` cannot be read as a config, or None for a regular file."""
    if stat.S_ISREG(mode):
        return None
    return next((why for test, why in _NOT_REGULAR if test(mode)), "is not a regular file")


def _read_text(path: Path, name: str, max_bytes: int) -> str:
    """Read ``path`` as UTF-8 text, refusing anything but a small regular text file.

    The file is looked at (``stat``) before it is opened, so a FIFO or a device is
    refused instead of blocking or reading forever; what was opened is checked again.
    """
    raw = _read_bytes(path, name, max_bytes)
    if len(raw) > max_bytes:
        raise _file_error(name, f"file is too large (more than {max_bytes} bytes)")
    if b"\0" in raw:
        raise _file_error(name, "not a text YAML file (it contains NUL bytes)")
    try:
        return raw.decode("utf-8-sig")  # a BOM from a Windows editor is harmless
    except UnicodeDecodeError as exc:
        raise _file_error(name, f"not a text YAML file (invalid UTF-8 at byte {exc.start})"
                          ) from None


def _file_error(name: str, message: str) -> ConfigError:
    return ConfigError(f"{name}: {message}", path=name)


def _read_bytes(path: Path, name: str, max_bytes: int) -> bytes:
    """Read at most ``max_bytes + 1`` bytes of ``path`` if it is a regular file in the limit."""
    def fail(message: str) -> ConfigError:
        return _file_error(name, message)

    try:
        if (why := _not_regular(path.stat().st_mode)) is not None:
            raise fail(why)
        with path.open("rb") as fh:
            info = os.fstat(fh.fileno())  # the file opened, if it was swapped since
            if (why := _not_regular(info.st_mode)) is not None:
                raise fail(why)
            if info.st_size > max_bytes:
                raise fail(f"file is too large ({info.st_size} bytes; the limit is {max_bytes})")
            return fh.read(max_bytes + 1)  # bounded even for a growing file
    except (FileNotFoundError, NotADirectoryError):
        raise fail("no such file") from None
    except IsADirectoryError:
        raise fail("is a directory, not a file") from None
    except PermissionError:
        raise fail("cannot read file (permission denied)") from None
    except ValueError:  # a NUL character in the name
        raise fail("not a valid file name") from None
    except OSError as exc:
        raise fail(f"cannot read file ({exc.strerror or exc})") from None


def _yaml_error_line(name: str, text: str, exc: yaml.YAMLError) -> str:
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        where = f"{name}:{mark.line + 1}:{mark.column + 1}" if mark is not None else name
        line = f"{where}: malformed YAML: {exc.problem or exc.context}"
        if exc.problem and exc.context:
            started = f" at line {exc.context_mark.line + 1}" if exc.context_mark else ""
            line += f" ({exc.context}{started})"
        return line
    if isinstance(exc, yaml.reader.ReaderError):
        # The C and Python readers count positions differently; find the character.
        char = chr(exc.character) if isinstance(exc.character, int) else str(exc.character)
        at = max(text.find(char), 0)
        line_no, col = text.count("\n", 0, at) + 1, at - text.rfind("\n", 0, at)
        return f"{name}:{line_no}:{col}: not a text YAML file ({exc.reason}: {char!r})"
    return f"{name}: malformed YAML: {exc}"


def load_yaml(path: str | Path, *, max_bytes: int = 2_000_000) -> tuple[Any, NodeIndex]:
    """Read one YAML document as plain data, with the position of every value.

    Parameters
    ----------
    path
        The file to read; named as given in error messages.
    max_bytes
        Larger files are refused before parsing.

    Returns
    -------
    data : Any
        Dicts with string keys, lists and scalars (aliases copied, so a tree).
    index : NodeIndex
        Field path to 1-based (line, column) where each value starts.

    Raises
    ------
    ConfigError
        For anything wrong with the file, naming it and the line where possible.
    """
    name = str(path)
    text = _read_text(Path(path), name, max_bytes)
    loader = None
    try:
        loader = _GuardedLoader(text, name)  # the pure-Python reader checks text here
        root = loader.compose_single()
        if root is None or (root.tag == _TAG + "null" and root.value == ""):
            raise ConfigError(f"{name}: file is empty (expected a mapping of keys)", path=name)
        return loader.build(root)
    except yaml.YAMLError as exc:
        raise ConfigError(_yaml_error_line(name, text, exc), path=name) from None
    finally:
        if loader is not None:
            loader.dispose()
