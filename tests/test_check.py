"""`shader-grader check` end to end (issue 3): statuses, exit codes, input handling, reports."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from grader import api, pictures
from grader.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent
TEMPLATE = ROOT / "grader" / "data" / "student_templates"
REFS = ROOT / "grader" / "data" / "reference_shaders"
GOOD_SM = (REFS / "shadow_mapping.frag").read_text()


def cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "grader", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
        env={**os.environ, **(env or {})},
    )


def write(tmp_path: Path, name: str, data: bytes | str) -> Path:
    p = tmp_path / name
    p.write_bytes(data.encode() if isinstance(data, str) else data)
    return p


@pytest.mark.parametrize(
    "ref,exercise",
    [
        ("normal_mapping_blinn.frag", "normal-mapping"),
        ("normal_mapping_phong.frag", "normal-mapping"),
        ("shadow_mapping.frag", "shadow-mapping"),
    ],
)
def test_references_pass_with_full_marks(ref: str, exercise: str) -> None:
    out = cli("check", str(REFS / ref), "--exercise", exercise, "--format", "json")
    report = json.loads(out.stdout)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr
    assert report["passed"] and report["score"] == report["max_score"] == 100, report["score"]
    assert report["status"] == "graded" and not report["diagnoses"]


@pytest.mark.parametrize("name", ["normal_mapping.frag", "shadow_mapping.frag"])
def test_templates_fail_with_useful_hints(name: str) -> None:
    out = cli("check", str(TEMPLATE / name))
    assert out.returncode == 1, out.stderr
    assert "NOT PASSED" in out.stdout
    assert "unchanged template" in out.stdout, out.stdout
    assert "\x1b[" not in out.stdout, "colour codes written to a pipe"


def test_json_is_one_object_with_the_spec_keys() -> None:
    out = cli("check", str(TEMPLATE / "normal_mapping.frag"), "--format", "json")
    report = json.loads(out.stdout)  # nothing else on stdout
    for key in (
        "schema_version",
        "exercise",
        "submission",
        "status",
        "passed",
        "score",
        "max_score",
        "checks",
    ):
        assert key in report, key
    assert report["submission"] == str(TEMPLATE / "normal_mapping.frag")
    for c in report["checks"]:
        assert {"id", "passed", "score", "max_score", "message", "hint"} <= set(c), c


def test_usage_errors_exit_2() -> None:
    missing = cli("check", "no/such/file.frag")
    assert missing.returncode == 2 and "no such file" in missing.stderr, missing.stderr
    assert missing.stderr.count("\n") == 1, f"one line expected: {missing.stderr!r}"
    assert cli("check", str(TEMPLATE / "normal_mapping.frag"), "--bogus").returncode == 2
    assert cli("check", str(TEMPLATE / "normal_mapping.frag"), "--exercise", "nope").returncode == 2


def test_ambiguous_exercise_is_a_usage_error(tmp_path: Path) -> None:
    f = write(
        tmp_path, "solution.frag", "#version 330 core\nout vec4 c;\nvoid main(){c=vec4(1);}\n"
    )
    out = cli("check", str(f))
    assert out.returncode == 2 and "--exercise" in out.stderr, out.stderr


def test_broken_rubric_is_a_usage_error_naming_file_and_key(tmp_path: Path) -> None:
    rubric = (ROOT / "grader" / "data" / "scenes" / "shadow-mapping" / "rubric.yaml").read_text()
    f = write(tmp_path, "r.yaml", rubric.replace("weight: 25", "wieght: 25"))
    out = cli("check", str(REFS / "shadow_mapping.frag"), "--rubric", str(f))
    assert out.returncode == 2, out.stdout
    assert "r.yaml" in out.stderr and "shadow_placement" in out.stderr, out.stderr
    with pytest.raises(ConfigError):
        api.check(path=REFS / "shadow_mapping.frag", rubric=f)


def graded(tmp_path: Path, name: str, data: bytes | str, **kw: Any) -> dict[str, Any]:
    return api.check(path=write(tmp_path, name, data), **kw).to_json()


def test_compile_error_maps_to_the_students_line(tmp_path: Path) -> None:
    src = GOOD_SM.replace(
        "    vec3 ambient = kAmbient * albedo;", "    vec3 ambient = kAmbient * albedo\n    oops;"
    )
    line = src.split("\n").index("    oops;") + 1
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    assert report["status"] == "compile_error" and not report["passed"]
    first = report["compile_errors"][0]
    assert first["line"] in (line - 1, line), (
        f"error on line {first['line']}, the mistake is on {line}"
    )
    assert "oops" in first["source"] or "albedo" in first["source"], first
    assert report["checks"][0]["id"] == "compiles"
    assert all(c["score"] == 0 for c in report["checks"])


def test_hlsl_in_a_glsl_file_gets_a_hint(tmp_path: Path) -> None:
    src = GOOD_SM.replace(
        "vec3 albedo = texture(diffuseMap, uv).rgb;", "float3 albedo = tex2D(diffuseMap, uv).rgb;"
    )
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    assert report["status"] == "compile_error"
    assert "HLSL" in report["checks"][0]["hint"] and "float3 -> vec3" in report["checks"][0]["hint"]


def test_unknown_name_gets_a_hint(tmp_path: Path) -> None:
    src = GOOD_SM.replace(
        "uniform float kDiffuse;", "uniform float kDiffuse;\nin vec3 viewDirTS;"
    ).replace("vec3 n = normalize(worldNormal);", "vec3 n = normalize(worldNormal + normalMapX);")
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    assert report["status"] == "compile_error"
    assert "normalMapX" in report["checks"][0]["hint"], report["checks"][0]


def test_timeout_is_a_result(tmp_path: Path) -> None:
    heavy = ROOT / "tests" / "corpus" / "shadow-mapping" / "fail_timeout_pcf.frag"
    out = cli("check", str(heavy), "--timeout", "2", "--format", "json")
    report = json.loads(out.stdout)
    assert out.returncode == 1 and report["status"] == "timeout", report["status"]
    assert "2 s" in report["message"]


@pytest.mark.parametrize(
    "name,data,words",
    [
        ("empty.frag", b"", "empty"),
        ("binary.frag", b"\x7fELF\x00\x00\x01" * 50, "not a text file"),
        ("huge.frag", b"// x\n" * 60000, "larger than 256 KiB"),
        ("nocode.frag", b"   \n\n  \t", "empty"),
    ],
)
def test_garbage_is_invalid_input(tmp_path: Path, name: str, data: bytes, words: str) -> None:
    report = graded(tmp_path, name, data, exercise="normal-mapping")
    assert report["status"] == "invalid_input" and not report["passed"]
    assert words in report["message"], report["message"]
    assert len(report["checks"]) == 7 and all(c["score"] == 0 for c in report["checks"])


def test_garbage_exit_status_is_1(tmp_path: Path) -> None:
    f = write(tmp_path, "x.frag", b"\x00\x01\x02")
    out = cli("check", str(f), "--exercise", "shadow-mapping", "--format", "json")
    assert out.returncode == 1 and json.loads(out.stdout)["status"] == "invalid_input"


def test_missing_version_line(tmp_path: Path) -> None:
    report = graded(
        tmp_path, "s.frag", GOOD_SM.replace("#version 330 core\n", ""), exercise="shadow-mapping"
    )
    assert report["status"] == "compile_error"
    assert "#version" in report["compile_errors"][0]["message"]


def test_unsupported_version_line(tmp_path: Path) -> None:
    report = graded(
        tmp_path,
        "s.frag",
        GOOD_SM.replace("#version 330 core", "#version 300 es"),
        exercise="shadow-mapping",
    )
    assert report["status"] == "compile_error"
    assert "not supported" in report["compile_errors"][0]["message"]


def test_bom_crlf_and_windows_1250_are_graded(tmp_path: Path) -> None:
    src = GOOD_SM.replace("// Reference", "// Rješenje: čćđšž").replace("\n", "\r\n")
    data = b"\xef\xbb\xbf" + src.encode("cp1250")
    report = graded(tmp_path, "sjena.frag", data, exercise="shadow-mapping")
    assert report["status"] == "graded" and report["passed"], report.get("compile_errors")
    warnings = " ".join(report["warnings"])
    assert "byte order mark" in warnings and "Windows-1250" in warnings, warnings


def test_unused_uniforms_and_other_output_names_are_fine(tmp_path: Path) -> None:
    # the tangent-space Phong reference declares neither lightPos, eyePos nor the world inputs
    src = (REFS / "normal_mapping_phong.frag").read_text().replace("fragColor", "outColour")
    assert "eyePos" not in src and "worldPos" not in src
    report = graded(tmp_path, "nm.frag", src, exercise="normal-mapping")
    assert report["status"] == "graded" and report["passed"], [
        c["message"] for c in report["checks"]
    ]


def test_ignoring_light_color_fails_the_spotlight_check(tmp_path: Path) -> None:
    src = GOOD_SM.replace("uniform vec3 lightColor;\n", "").replace("* lightColor", "* vec3(1.0)")
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    spot = next(c for c in report["checks"] if c["id"] == "spotlight")
    assert not spot["passed"] and "lightColor" in spot["hint"], spot


def test_html_report_is_written(tmp_path: Path) -> None:
    out = tmp_path / "r.html"
    report = api.check(path=TEMPLATE / "shadow_mapping.frag", html=out).to_json()
    text = out.read_text()
    assert report["status"] == "graded"
    shown = pictures.SHOWN
    # reference, student, difference per pose; and why shadow edges look jagged (explore)
    assert text.count("data:image/webp;base64,") == 3 * shown + 1, text.count("data:image/webp")
    assert len(text.encode()) <= 150_000, f"the report is {len(text.encode())} bytes"
    for c in report["checks"]:
        assert c["id"] in text


def test_overflowing_colours_are_graded_with_valid_json(tmp_path: Path) -> None:
    src = (
        (REFS / "normal_mapping_blinn.frag")
        .read_text()
        .replace("fragColor = vec4(ambient + diffuse + specular, 1.0);", "fragColor = vec4(3e38);")
    )
    f = write(tmp_path, "huge.frag", src)
    out = cli("check", str(f), "--exercise", "normal-mapping", "--format", "json")
    report = json.loads(out.stdout)  # strict JSON: no Infinity
    assert out.returncode == 1 and report["status"] == "graded", report["status"]
    assert "Warning" not in out.stderr, out.stderr[-500:]


def test_gl_fragcolor_with_extension_lines(tmp_path: Path) -> None:
    src = GOOD_SM.replace(
        "#version 330 core\n",
        "#version 330 core\n#extension GL_ARB_shading_language_420pack : enable\n",
    )
    src = src.replace("out vec4 fragColor;\n", "").replace("fragColor", "gl_FragColor")
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    assert report["status"] == "graded" and report["passed"], report.get("compile_errors")


def test_empty_file_named_for_its_exercise_is_invalid_input(tmp_path: Path) -> None:
    f = write(tmp_path, "shadow_mapping.frag", b"")
    out = cli("check", str(f), "--format", "json")
    assert out.returncode == 1 and json.loads(out.stdout)["status"] == "invalid_input", out.stderr


def test_a_folder_is_a_usage_error(tmp_path: Path) -> None:
    out = cli("check", str(tmp_path), "--exercise", "normal-mapping")
    assert out.returncode == 2 and "batch" in out.stderr, out.stderr


def test_our_broken_scene_data_exits_2(tmp_path: Path) -> None:
    import shutil

    data = tmp_path / "data"
    for d in ("scenes", "reference_shaders", "student_templates"):
        shutil.copytree(ROOT / "grader" / "data" / d, data / d)
    (data / "scenes" / "shadow-mapping" / "analysis.frag").write_text(
        "#version 330 core\ngarbage\n"
    )
    out = cli(
        "check",
        str(REFS / "shadow_mapping.frag"),
        "--exercise",
        "shadow-mapping",
        env={"SHADER_GRADER_DATA": str(data)},
    )
    assert out.returncode == 2, (out.returncode, out.stdout[-500:], out.stderr[-500:])
    assert out.stderr.count("\n") == 1, out.stderr


def test_hlsl_mip_filter_on_the_shadow_map_samples_level_0(tmp_path: Path) -> None:
    src = (REFS / "shadow_mapping.fx").read_text()
    assert "MipFilter = None" in src or "MipFilter = NONE" in src
    src = src.replace("MipFilter = None", "MipFilter = Linear").replace(
        "MipFilter = NONE", "MipFilter = LINEAR"
    )
    report = graded(tmp_path, "s.fx", src, exercise="shadow-mapping")
    assert report["passed"] and report["score"] == 100, [
        c["message"] for c in report["checks"] if not c["passed"]
    ]


def test_json_usage_error_is_one_json_object(tmp_path: Path) -> None:
    """A CI job that parses stdout gets an object even when the call is wrong (issue 11)."""
    res = cli("check", str(tmp_path / "missing.frag"), "--format", "json")
    assert res.returncode == 2, res
    obj = json.loads(res.stdout)
    assert obj["status"] == "usage_error" and "no such file" in obj["error"], obj
    assert "no such file" in res.stderr, res.stderr


def test_render_of_a_shader_that_does_not_compile_leaves_no_folder(tmp_path: Path) -> None:
    bad = write(
        tmp_path, "bad.frag", "#version 330 core\nout vec4 c;\nvoid main(){ c = vec4(1.0) }\n"
    )
    out = tmp_path / "pictures"
    res = cli("render", str(bad), "--exercise", "normal-mapping", "--out", str(out))
    assert res.returncode == 1 and "does not compile" in res.stderr, res
    assert not out.exists(), f"{out} left behind: {list(out.iterdir())}"


def test_a_missing_semicolon_is_named_on_its_own_line(tmp_path: Path) -> None:
    """Mesa reports "unexpected '}', expecting ',' or ';'" on the line that lacks it when the
    code goes on after the missing ';' on the same line (the previous-line case is Mesa's
    usual one: it notices only on the next line)."""
    src = GOOD_SM.replace(
        "    vec3 ambient = kAmbient * albedo;", "    vec3 ambient = kAmbient * albedo }"
    )
    line = next(i for i, t in enumerate(src.split("\n"), 1) if "albedo }" in t)
    report = graded(tmp_path, "s.frag", src, exercise="shadow-mapping")
    first = report["compile_errors"][0]
    assert first["line"] == line and first["message"].startswith("missing ';' before"), first
    assert f"Add the ';' before '}}' on line {line}." in report["checks"][0]["hint"], report[
        "checks"
    ][0]["hint"]
