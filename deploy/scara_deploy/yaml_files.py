"""YAML for the launcher's own readers (deploy/placement.yaml, deploy/dds/topics.yaml), with PyYAML.

The C++ loaders (yaml-cpp) accept any valid YAML: flow or block style, comments anywhere, quoted
keys. Regular expressions over lines did not, so valid files were refused. Every mapping returned
here remembers the line of each key, so an error can still name file, line, key and rule, and a
key given twice is refused (PyYAML would silently keep the last one).
"""
import yaml


class YamlFileError(Exception):
    """A file that cannot be read or is not the YAML it should be; the text names file (and line)."""


class _KeyError(Exception):
    def __init__(self, line, text):
        super().__init__(text)
        self.line, self.text = line, text


class LineMap(dict):
    """A mapping that knows the 1-based line of each of its keys (`line_of`)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.lines = {}
        self.start_line = None

    def line_of(self, key):
        return self.lines.get(key, self.start_line)


class _Loader(yaml.SafeLoader):
    pass


def _construct_mapping(loader, node):
    loader.flatten_mapping(node)
    result = LineMap()
    result.start_line = node.start_mark.line + 1
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise _KeyError(key_node.start_mark.line + 1, "a key must be a plain value")
        if key in result:
            raise _KeyError(key_node.start_mark.line + 1, f"'{key}' appears twice in one mapping")
        result[key] = loader.construct_object(value_node, deep=True)
        result.lines[key] = key_node.start_mark.line + 1
    return result


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def load_text(text, path):
    """The document in `text` (read from `path`, which names it in errors)."""
    try:
        return yaml.load(text, Loader=_Loader)
    except _KeyError as error:
        raise YamlFileError(f"{path}:{error.line}: {error.text}") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else path
        problem = getattr(error, "problem", None) or str(error)
        raise YamlFileError(f"{where}: not valid YAML: {problem}") from None


def load_file(path):
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as error:
        raise YamlFileError(f"{path}: cannot be read ({error.strerror})") from None
    return load_text(text, path)


def where(path, mapping, key=None):
    """'path:line' of `key` in `mapping` (or of the mapping itself), 'path' when unknown."""
    line = mapping.line_of(key) if isinstance(mapping, LineMap) else None
    return f"{path}:{line}" if line else path
