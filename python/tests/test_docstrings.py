# SPDX-License-Identifier: BSD-3-Clause
"""Every public class, function, method and property of the module says what it does (help(octoray.X))."""
import inspect

import octoray

# Inherited from object / pybind11 / OSError, documented by Python itself.
INHERITED = {"args", "characters_written", "errno", "filename", "filename2", "strerror", "with_traceback",
             "add_note"}


def described(obj):
    """True when the docstring holds more than pybind11's signature lines."""
    lines = [line.strip() for line in (obj.__doc__ or "").splitlines() if line.strip()]  # not inherited
    return any(not (line.endswith(")") or "->" in line) or not line.split("(")[0].isidentifier() for line in lines)


def public_members():
    for name in dir(octoray):
        if name.startswith("_"):
            continue
        obj = getattr(octoray, name)
        yield name, obj
        if inspect.isclass(obj):
            for member in dir(obj):
                if member in INHERITED or (member.startswith("_") and member not in ("__init__", "__iter__", "__next__")):
                    continue
                if member == "__init__" and obj.__init__ is object.__init__:
                    continue
                yield f"{name}.{member}", getattr(obj, member)


def test_every_public_name_has_a_docstring():
    names = dict(public_members())
    assert {"Mapper", "Tree", "MlsMap", "open_scans", "read_tree", "IoError"} <= names.keys()
    assert "Tree.cast_rays" in names
    missing = [name for name, obj in names.items() if not described(obj)]
    assert not missing, f"no docstring: {missing}"
