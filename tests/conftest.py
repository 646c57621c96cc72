"""Shared fixtures: the one GL context of the test session, and the golden-image flag."""

from __future__ import annotations

from collections.abc import Iterator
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
