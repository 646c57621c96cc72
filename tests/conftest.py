"""Shared fixtures: the one GL context of the test session, the golden-image flag, and the
report schema every report of the tests is validated against."""

from __future__ import annotations

import functools
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from grader import gl


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        help="rewrite tests/golden/*.png from the current renders (review the diff!)",
    )


@pytest.fixture(scope="session")
def gl_ctx() -> Iterator[Any]:
    """The only place tests create a GL context; checks the GL error flag after the session."""
    ctx = gl.shared_context()
    assert ctx.error == "GL_NO_ERROR", f"GL error before any test: {ctx.error}"
    yield ctx
    error = ctx.error
    assert error == "GL_NO_ERROR", f"GL error left by the tests: {error}"


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-goldens"))


# -- every report the tests make is checked against the published schema ---------------------

SCHEMA = Path(__file__).resolve().parent.parent / "docs" / "report.schema.json"


@functools.cache
def _validator() -> Any:
    import jsonschema

    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def assert_valid_report(obj: Any) -> None:
    """Fails with the first schema violation, naming where in the report it is."""
    errors = sorted(_validator().iter_errors(obj), key=lambda e: list(e.path))
    assert not errors, (
        f"report violates docs/report.schema.json at {'/'.join(map(str, errors[0].path))}: "
        f"{errors[0].message}"
    )


@pytest.fixture(autouse=True, scope="session")
def _reports_follow_the_schema() -> Iterator[None]:
    """Report.to_json is how every report leaves the core (CLI, workers, batch): validate each."""
    from grader.report.model import Report

    plain = Report.to_json

    def checked(self: Report) -> dict[str, Any]:
        out = plain(self)
        assert_valid_report(out)
        return out

    Report.to_json = checked  # type: ignore[method-assign]
    yield
    Report.to_json = plain  # type: ignore[method-assign]


# -- the student kit, built once for the session (tests/test_kit.py, tests/test_corpus.py) -----


@pytest.fixture(scope="session")
def kit_zip(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`shader-grader kit build` as a TA runs it: the zip students install."""
    from grader import api

    out = tmp_path_factory.mktemp("kit") / "kit.zip"
    api.build_kit(out=out)
    return out


@pytest.fixture(scope="session")
def kit_folder(kit_zip: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The kit unpacked: its top folder."""
    import zipfile

    where = tmp_path_factory.mktemp("kit-unpacked")
    with zipfile.ZipFile(kit_zip) as z:
        z.extractall(where)
    (top,) = where.iterdir()
    return top
