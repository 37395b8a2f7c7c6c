"""scripts/_tables.py: the formatting the validation-page scripts share."""

import doctest
import importlib.util
from pathlib import Path

_PATH = Path(__file__).resolve().parents[1] / "scripts" / "_tables.py"


def _module():
    spec = importlib.util.spec_from_file_location("_tables", _PATH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_pct_formats_the_relative_error_and_marks_missing_values():
    t = _module()
    assert t.pct(3.51, 3.16) == "+11.1 %"
    assert t.pct(0.9, 1.0) == "-10.0 %"
    assert t.pct(float("inf"), 1.0) == "n/a"
    assert t.pct(1.0, float("nan")) == "n/a"


def test_write_page_joins_the_lines(tmp_path):
    t = _module()
    out = t.write_page(tmp_path / "page.md", ["# title", "", "text", ""])
    assert out.read_text(encoding="utf-8") == "# title\n\ntext\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["page.md"]  # no temporary left


def test_doctests():
    res = doctest.testmod(_module())
    assert res.attempted > 0 and res.failed == 0
