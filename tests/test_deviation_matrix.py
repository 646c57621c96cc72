"""The one-deviation matrix: each single deviation fails exactly its own checks.

For every known mistake (`scenes/*/mistakes/*.frag`, header `checks:`) and for the classes of
deviation seen in real code (a constant in place of a uniform, lightColor left out of one term,
a gamma curve, a halved light, a decoded normal left unnormalised), graded alone:
- the checks that fail on their own are exactly the declared ones (`image_match`, the
  whole-image summary, aside), every other failing check is "not measured" because of one of
  them;
- a known mistake is named first by its own diagnosis.
The agreement is printed (`pytest -s`). Disagreements still open are listed in KNOWN with the
reason; such an entry fails the test once the grader gets it right, so the list only shrinks.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from grader.engine import Grader
from grader.mistakes import load_mistakes
from grader.paths import EXERCISES
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
REFS = ROOT / "grader" / "data" / "reference_shaders"


@dataclass(frozen=True)
class Deviation:
    name: str
    exercise: str
    source: str
    own: frozenset[str]  # checks that must fail on their own (image_match aside)
    mistake: str | None = None  # the known mistake that must be named first


def _edit(file: str, old: str, new: str, count: int = 1) -> str:
    src = (REFS / file).read_text(encoding="utf-8")
    out = re.sub(old, new, src, count=count)
    assert out != src, f"{old!r} not found in {file}"
    return out


NM, PH, SM = "normal_mapping_blinn.frag", "normal_mapping_phong.frag", "shadow_mapping.frag"
CLASSES = [
    Deviation(
        "literal diffuse weight",
        "normal-mapping",
        _edit(NM, r"kDiffuse \*", "0.7 *"),
        frozenset({"base_lighting"}),
    ),
    Deviation(
        "diffuse without lightColor",
        "normal-mapping",
        _edit(NM, r"\* albedo \* lightColor;", "* albedo;"),
        frozenset({"base_lighting"}),
    ),
    Deviation(
        "specular without lightColor",
        "normal-mapping",
        _edit(NM, r"shininess\) \* lightColor;", "shininess) * vec3(1.0);"),
        frozenset({"specular"}),
    ),
    Deviation(
        "Lambert factor not clamped (negative light)",
        "normal-mapping",
        _edit(NM, r"max\(dot\(n, l\), 0\.0\)", "dot(n, l)"),
        frozenset({"base_lighting"}),
    ),
    # a diffuse law that lights the side turned away from the light: base_lighting's (the
    # law), not normal_map's (the normal is right)
    Deviation(
        "half-Lambert diffuse law",
        "normal-mapping",
        _edit(NM, r"max\(dot\(n, l\), 0\.0\)", "(dot(n, l) * 0.5 + 0.5)"),
        frozenset({"base_lighting"}),
    ),
    # the decoded normal negated (a LearnOpenGL-derived shader's "why is it inverted??"): light
    # on the side turned away only, no diffuse law of the right normal's
    Deviation(
        "decoded normal negated",
        "normal-mapping",
        _edit(
            NM,
            r"normalize\(tbn \* \(texture\(normalMap, uv\)\.rgb \* 2\.0 - 1\.0\)\)",
            "normalize(tbn * -(texture(normalMap, uv).rgb * 2.0 - 1.0))",
        ),
        frozenset({"normal_map"}),
    ),
    Deviation(
        "half-Lambert squared (Valve)",
        "normal-mapping",
        _edit(NM, r"max\(dot\(n, l\), 0\.0\)", "pow(dot(n, l) * 0.5 + 0.5, 2.0)"),
        frozenset({"base_lighting"}),
    ),
    # a light that falls off with the distance (opengl-tutorial's LightPower / d^2): the
    # light's law, base_lighting's (and specular's where the highlight falls off too), not
    # the normal's
    Deviation(
        "diffuse falls off as 1/d^2",
        "normal-mapping",
        _edit(
            NM,
            r"ambient \+ diffuse \+ specular",
            "ambient + diffuse * 16.0 / pow(distance(lightPos, worldPos), 2.0) + specular",
        ),
        frozenset({"base_lighting"}),
    ),
    Deviation(
        "diffuse and specular fall off as 1/d",
        "normal-mapping",
        _edit(
            NM,
            r"ambient \+ diffuse \+ specular",
            "ambient + (diffuse + specular) * 4.0 / distance(lightPos, worldPos)",
        ),
        frozenset({"base_lighting", "specular"}),
    ),
    Deviation(
        "literal specular weight",
        "normal-mapping",
        _edit(NM, r"kSpecular \*", "0.5 *"),
        frozenset({"specular"}),
    ),
    Deviation(
        "decoded normal not renormalised (the handout asks only to scale to [-1, 1])",
        "normal-mapping",
        _edit(
            NM,
            r"normalize\(tbn \* \(texture\(normalMap, uv\)\.rgb \* 2\.0 - 1\.0\)\)",
            "tbn * (texture(normalMap, uv).rgb * 2.0 - 1.0)",
        ),
        frozenset(),
    ),
    Deviation(
        "decoded normal not renormalised, Phong in tangent space",
        "normal-mapping",
        _edit(
            PH,
            r"normalize\(texture\(normalMap, uv\)\.rgb \* 2\.0 - 1\.0\)",
            "texture(normalMap, uv).rgb * 2.0 - 1.0",
        ),
        frozenset(),
    ),
    Deviation(
        "both maps read with textureLod(.., 0)",
        "normal-mapping",
        _edit(NM, r"texture\((diffuseMap|normalMap), uv\)", r"textureLod(\1, uv, 0.0)", count=0),
        frozenset(),
    ),
    Deviation(
        "both maps read with texelFetch",
        "normal-mapping",
        _edit(
            NM,
            r"texture\((diffuseMap|normalMap), uv\)",
            r"texelFetch(\1, ivec2(fract(uv) * vec2(textureSize(\1, 0))), 0)",
            count=0,
        ),
        frozenset(),
    ),
    # an output curve is one deviation (base_lighting names it); every term is measured with
    # it undone
    Deviation(
        "gamma curve on the output",
        "normal-mapping",
        _edit(
            NM,
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "fragColor = vec4(pow(ambient + diffuse + specular, vec3(1.0 / 2.2)), 1.0);",
        ),
        frozenset({"base_lighting"}),
    ),
    Deviation(
        "Reinhard tone map on the output, Phong",
        "normal-mapping",
        _edit(
            PH,
            r"fragColor = vec4\((.*)\);",
            r"vec4 c = vec4(\1); fragColor = vec4(c.rgb / (c.rgb + vec3(1.0)), 1.0);",
        ),
        frozenset({"base_lighting"}),
    ),
    Deviation(
        "exposure tone map on the output (LearnOpenGL HDR, exposure 1.0)",
        "normal-mapping",
        _edit(
            NM,
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "fragColor = vec4(vec3(1.0) - exp(-(ambient + diffuse + specular) * 1.0), 1.0);",
        ),
        frozenset({"base_lighting"}),
    ),
    # confined to the top (+y) face, which only the "top" light's poses show lit
    Deviation(
        "normal map ignored on the top face",
        "normal-mapping",
        _edit(
            NM,
            r"(    vec3 l = normalize\(lightPos - worldPos\);)",
            r"    if (worldNormal.y > 0.5) n = normalize(worldNormal);\n\1",
        ),
        frozenset({"normal_map"}),
    ),
    Deviation(
        "tangent flipped on the top face",
        "normal-mapping",
        _edit(
            NM,
            r"(    vec3 n = normalize\(tbn)",
            r"    if (worldNormal.y > 0.5) tbn[0] = -tbn[0];\n\1",
        ),
        frozenset({"normal_map"}),
    ),
    Deviation(
        "specular missing on the top face",
        "normal-mapping",
        _edit(
            NM,
            r"(    fragColor = )",
            r"    if (worldNormal.y > 0.5) specular = vec3(0.0);\n\1",
        ),
        frozenset({"specular"}),
    ),
    Deviation(
        "gamma curve on the output",
        "shadow-mapping",
        _edit(
            SM,
            r"fragColor = vec4\((ambient(?: \+ diffuse)?), 1\.0\);",
            r"fragColor = vec4(pow(\1, vec3(1.0 / 2.2)), 1.0);",
            count=0,
        ),
        frozenset({"spotlight"}),
    ),
    Deviation(
        "shadowed points lit by the light's colour (kAmbient * albedo * lightColor)",
        "shadow-mapping",
        _edit(
            SM,
            r"fragColor = vec4\(ambient, 1\.0\);",
            "fragColor = vec4(ambient * lightColor, 1.0);",
        ),
        frozenset({"shadow_ambient_only"}),
    ),
    Deviation(
        "shadows dropped near the cone's fringe",
        "shadow-mapping",
        _edit(
            SM,
            r"    if \(!lit\) \{",
            "    if (spot < 1.0) lit = true;  // only inside the inner cone\n    if (!lit) {",
        ),
        frozenset({"shadow_placement"}),
    ),
    Deviation(
        "shadows skipped on receivers the light grazes",
        "shadow-mapping",
        _edit(SM, r"    if \(!lit\) \{", "    if (dot(n, l) < 0.35) lit = true;\n    if (!lit) {"),
        frozenset({"shadow_placement"}),
    ),
    Deviation(
        "literal light colour",
        "shadow-mapping",
        _edit(SM, r"\* albedo \* lightColor;", "* albedo * vec3(1.0);"),
        frozenset({"spotlight"}),
    ),
    Deviation(
        "halved light",
        "shadow-mapping",
        _edit(
            SM,
            r"fragColor = vec4\((ambient(?: \+ diffuse)?), 1\.0\);",
            r"fragColor = vec4(0.5 * (\1), 1.0);",
            count=0,
        ),
        frozenset({"spotlight"}),
    ),
    Deviation(
        "literal diffuse weight",
        "shadow-mapping",
        _edit(SM, r"kDiffuse \*", "0.8 *"),
        frozenset({"spotlight"}),
    ),
    Deviation(
        "literal ambient weight (in shadow too)",
        "shadow-mapping",
        _edit(SM, r"kAmbient \*", "0.3 *"),
        frozenset({"spotlight"}),
    ),
    # High Fidelity's 4-tap PCF, half a texel of the 1024 map either way: soft edges a texel
    # wide, the lab's shadow otherwise
    Deviation(
        "4-tap PCF half a texel wide",
        "shadow-mapping",
        _edit(
            SM,
            r"float stored = texture\(shadowMap, st\)\.x;\n    bool lit = stored >= "
            r"viewPosLight\.z / xMaxDepth - 0\.01;",
            "float d = viewPosLight.z / xMaxDepth - 0.01, h = 0.5 / 1024.0, vis = 0.0;\n"
            "    for (int i = 0; i < 4; i++)\n"
            "        vis += step(d, texture(shadowMap, st + h * vec2(i / 2 * 2 - 1, i % 2 * 2 - 1)).x);\n"
            "    vis *= 0.25;\n    bool lit = vis > 0.0;",
        ).replace(
            "vec3 diffuse = kDiffuse",
            "vec3 diffuse = vis * kDiffuse",
        ),
        frozenset(),
    ),
    # LearnOpenGL's style: the whole light in constants of the shader's own, no kAmbient,
    # kDiffuse or lightColor; its shadow is still its own ambient light
    Deviation(
        "the light in constants of its own",
        "shadow-mapping",
        _edit(SM, r"kAmbient \* albedo;", "0.3 * albedo;")
        .replace("kDiffuse *", "0.6 *")
        .replace("* albedo * lightColor;", "* albedo;"),
        frozenset({"spotlight"}),
    ),
    # the far sides of the letters pass the test as lit (the depth pass stores them): an
    # unclamped n.l makes them darker than the ambient term, which only spotlight looks at
    Deviation(
        "diffuse term not clamped (shadow mapping)",
        "shadow-mapping",
        _edit(SM, r"max\(dot\(n, l\), 0\.0\)", "dot(n, l)"),
        frozenset({"spotlight"}),
    ),
    # LearnOpenGL's CalcSpotLight: ambient *= intensity; the shadows are still ambient only
    Deviation(
        "spot factor on the ambient term too",
        "shadow-mapping",
        _edit(
            SM, r"vec3 ambient = kAmbient \* albedo;", "vec3 ambient = kAmbient * albedo * spot;"
        ),
        frozenset({"spotlight"}),
    ),
    # the point-light idiom's radial distance against the map's planar depth: lit surfaces
    # shadow themselves (acne) and the shadows hold the reference's and more
    Deviation(
        "radial distance compared with the planar depth",
        "shadow-mapping",
        _edit(
            SM,
            r"(?<=bool lit = stored >= )viewPosLight\.z / xMaxDepth - 0\.01",
            "length(worldPos - lightPos) / xMaxDepth - 0.01",
        ),
        frozenset({"shadow_placement", "no_acne"}),
    ),
    # LearnOpenGL's point light: 1 / (1 + 0.09 d + 0.032 d^2) on every term; base_lighting's
    # (the light falls off), and the highlight's strength with it
    Deviation(
        "attenuation on every term",
        "normal-mapping",
        _edit(
            NM,
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "float d = length(lightPos - worldPos);\n"
            "    fragColor = vec4((ambient + diffuse + specular) / (1.0 + 0.09 * d + 0.032 * d * d), 1.0);",
        ),
        frozenset({"base_lighting"}),
    ),
    # the half vector left unnormalised: pow() of a base above 1 (Inf at the sharpest stress
    # pose); the highlight's shape and finiteness, not the view vector
    Deviation(
        "half vector not normalised",
        "normal-mapping",
        _edit(NM, r"vec3 h = normalize\(l \+ v\);", "vec3 h = l + v;"),
        frozenset({"finite_output", "specular"}),
    ),
    # the spot cosine taken towards the light (the minus lost): no direct light anywhere
    Deviation(
        "spot cosine towards the light",
        "shadow-mapping",
        _edit(
            SM,
            r"dot\(normalize\(worldPos - lightPos\), lightDir\)",
            "dot(normalize(lightPos - worldPos), lightDir)",
        ),
        frozenset({"spotlight"}),
    ),
    # Blinn-Phong with 4 * shininess (to look like Phong): the highlight's sharpness only
    Deviation(
        "Blinn exponent four times shininess",
        "normal-mapping",
        _edit(NM, r"shininess\)", "4.0 * shininess)"),
        frozenset({"specular"}),
    ),
]
MISTAKES = [
    Deviation(f"mistake {m.id}", ex, m.source, frozenset(m.checks) - {"image_match"}, mistake=m.id)
    for ex in EXERCISES
    for m in load_mistakes(ex)
]
#: Open disagreements, with why (none at present; an entry fails once the grader agrees).
KNOWN: dict[tuple[str, str], str] = {}
CASES = CLASSES + MISTAKES


@pytest.fixture(scope="module")
def graders() -> dict[str, Grader]:
    made = {ex: Grader(Settings(exercise=ex)) for ex in EXERCISES}
    yield made
    for g in made.values():
        g.close()


_seen: dict[tuple[str, str], bool] = {}


@pytest.mark.parametrize("dev", CASES, ids=[f"{d.exercise}/{d.name}" for d in CASES])
def test_one_deviation_fails_only_its_own_checks(
    graders: dict[str, Grader], dev: Deviation
) -> None:
    report = graders[dev.exercise].grade(source=dev.source.encode(), submission="dev.frag").report
    own = {c.id for c in report.checks if c.state == "failed" and c.id != "image_match"}
    causes = {c.id: c.cause for c in report.checks if c.state == "not_measured"}
    named = [d.id for d in report.diagnoses]
    problems = []
    if own != dev.own:
        problems.append(f"failed on their own {sorted(own)}, expected {sorted(dev.own)}")
    stray = {k: v for k, v in causes.items() if v not in own}
    if stray:
        problems.append(f"not measured because of checks that did not fail: {stray}")
    if dev.mistake is not None and named[:1] != [dev.mistake]:
        problems.append(f"diagnoses {named}, expected {dev.mistake} first")
    if not dev.own and not report.passed:
        problems.append(f"a correct variant did not pass ({report.score})")
    _seen[(dev.exercise, dev.name)] = not problems
    key = (dev.exercise, dev.name)
    if key in KNOWN:
        assert problems, f"{dev.name} now agrees: take it out of KNOWN ({KNOWN[key]})"
        pytest.xfail(f"known: {KNOWN[key]}; {'; '.join(problems)}")
    assert not problems, "; ".join(problems)


def test_matrix_agreement_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    """Runs after the cases (file order); prints the agreement for the closing notes."""
    if len(_seen) < len(CASES):
        pytest.skip("run the whole file to see the agreement")
    agree = sum(_seen.values())
    with capsys.disabled():
        print(
            f"\none-deviation matrix: {agree} of {len(_seen)} deviations fail exactly their own checks"
        )
    assert agree >= len(_seen) - len(KNOWN), f"{agree} of {len(_seen)} agree"


@pytest.mark.parametrize(
    "name", ["normal map ignored on the top face", "tangent flipped on the top face"]
)
def test_a_frame_wrong_on_one_face_is_named_with_that_face(
    graders: dict[str, Grader], name: str
) -> None:
    dev = next(d for d in CLASSES if d.name == name)
    report = graders[dev.exercise].grade(source=dev.source.encode(), submission="dev.frag").report
    check = next(c for c in report.checks if c.id == "normal_map")
    assert "on the +y face" in check.message, check.message
