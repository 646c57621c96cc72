"""Build a synthetic Moodle "download all submissions" zip for the batch benchmark.

    python benchmarks/make_moodle_zip.py --out /tmp/moodle-300.zip [--n 300]
        [--exercise normal-mapping] [--seed 1] [--worksheet /tmp/worksheet.csv]

Students get Croatian names (č ć đ š ž) and unique participant ids; their submissions come from
``tests/corpus/<exercise>/*.frag`` (correct and mistaken shaders), the reference shaders and the
template (a few inline shaders when the corpus is empty), laid out in every Moodle layout (≥ 4.1
folders, 3.x folders with a trailing ``_``, folders off, online text, subfolders), plus hostile
ones: empty, binary, huge, non-UTF-8, compile errors, heavy loops, only a PDF, two different
shaders, a vertex shader beside the fragment shader, zip-slip names and a symlink entry.
``--worksheet`` also writes the grading worksheet Moodle would export for the same students.

Then: ``shader-grader batch /tmp/moodle-300.zip --exercise normal-mapping --out /tmp/b300``.
"""

from __future__ import annotations

import argparse
import csv
import html
import io
import random
import re
import stat
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

FIRST = [
    "Ana",
    "Ivan",
    "Marija",
    "Luka",
    "Petra",
    "Marko",
    "Iva",
    "Josip",
    "Lucija",
    "Đuro",
    "Šime",
    "Željka",
    "Matej",
    "Dora",
    "Tin",
    "Nikolina",
    "Ćiril",
    "Zdenka",
    "Karlo",
    "Mia",
    "Filip",
    "Lana",
    "Hrvoje",
    "Tena",
    "Bruno",
    "Sara",
    "Dino",
    "Ema",
    "Žarko",
]
LAST = [
    "Kovačević",
    "Horvat",
    "Babić",
    "Marić",
    "Jurić",
    "Novak",
    "Knežević",
    "Vuković",
    "Đurić",
    "Šimić",
    "Žužić",
    "Čačić",
    "Ćorić",
    "Perić",
    "Božić",
    "Pavlović",
    "Grgić",
    "Matić",
    "Tomić",
    "Kos",
    "Šarić",
    "Lončar",
    "Filipović",
    "Čop",
    "Radić",
]

FALLBACK = {
    "normal-mapping": {
        "correct": b"""#version 330 core
in vec3 worldPos; in vec2 uv; in vec3 lightDirTS; in vec3 viewDirTS;
uniform sampler2D diffuseMap; uniform sampler2D normalMap;
uniform vec3 lightColor; uniform float kAmbient; uniform float kDiffuse;
uniform float kSpecular; uniform float shininess;
out vec4 fragColor;
void main() {
    vec3 n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 l = normalize(lightDirTS);
    vec3 v = normalize(viewDirTS);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float d = max(dot(n, l), 0.0);
    vec3 c = kAmbient * albedo + kDiffuse * d * albedo * lightColor
           + kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(c, 1.0);
}
""",
    },
    "shadow-mapping": {
        "correct": b"""#version 330 core
in vec3 worldPos; in vec3 worldNormal; in vec2 uv; in vec4 lightClipPos; in vec4 viewPosLight;
uniform sampler2D diffuseMap; uniform sampler2D shadowMap; uniform float xMaxDepth;
uniform vec3 lightPos; uniform vec3 lightDir; uniform float spotCosOuter;
uniform float spotCosInner; uniform vec3 lightColor; uniform float kAmbient;
uniform float kDiffuse;
out vec4 fragColor;
void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos),
                                                             lightDir));
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    vec3 c = kAmbient * albedo;
    if (!(stored < viewPosLight.z / xMaxDepth - 0.01))
        c += kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(c, 1.0);
}
""",
    },
}


def sources(exercise: str) -> list[tuple[str, bytes]]:
    """(file name, content) of the shaders to hand out, correct and mistaken."""
    found: list[tuple[str, bytes]] = []
    corpus = ROOT / "tests" / "corpus" / exercise
    found += [(p.name, p.read_bytes()) for p in sorted(corpus.glob("*.frag"))]
    stem = exercise.replace("-", "_")
    found += [
        (p.name, p.read_bytes())
        for p in sorted((ROOT / "grader" / "data" / "reference_shaders").glob(f"{stem}*.frag"))
    ]
    template = ROOT / "grader" / "data" / "student_templates" / f"{stem}.frag"
    if template.is_file():
        found.append((template.name, template.read_bytes()))
    if not found:
        good = FALLBACK[exercise]["correct"]
        found = [
            ("correct.frag", good),
            ("no_specular.frag", good.replace(b"kSpecular *", b"0.0 *")),
            ("swapped.frag", good.replace(b"max(dot(n, l), 0.0)", b"max(dot(l, l), 0.0)")),
        ]
    return found


def onlinetext_page(source: bytes) -> bytes:
    """How Moodle exports a pasted shader: one paragraph per line, HTML-escaped."""
    lines = source.decode("utf-8", errors="replace").splitlines()
    body = "".join(f"<p>{html.escape(line).replace('  ', '&nbsp; ')}</p>" for line in lines)
    return (
        f'<!DOCTYPE html><html><head><meta charset="UTF-8"></head><body>{body}</body></html>'
    ).encode()


def heavy_loop(source: bytes) -> bytes:
    text = source.decode("utf-8", errors="replace")
    loop = (
        "    float acc = 0.0;\n"
        "    for (int i = 0; i < 200000000; ++i) { acc += sin(float(i)); }\n"
        "    if (acc > 1e30) discard;\n"
    )
    return re.sub(
        r"void\s+main\s*\(\s*(void)?\s*\)\s*\{", lambda m: m.group() + "\n" + loop, text, count=1
    ).encode("utf-8")


def build(
    out: Path, *, n: int, exercise: str, seed: int, worksheet: Path | None = None
) -> dict[str, int]:
    rng = random.Random(seed)
    pool = sources(exercise)
    names: set[str] = set()
    counts: dict[str, int] = {}
    rows: list[list[str]] = []
    hostile = [
        "empty",
        "binary",
        "huge",
        "non-utf8",
        "compile-error",
        "heavy-loop",
        "pdf-only",
        "ambiguous",
        "with-vertex",
        "zip-slip",
        "symlink",
        "nested",
        "onlinetext-empty",
    ]
    kinds = hostile * max(1, n // 100)  # ~13 % hostile
    kinds += ["normal"] * (n - len(kinds))
    rng.shuffle(kinds)
    stem = exercise.replace("-", "_")
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as zf:

        def put(name: str, data: bytes, mode: int = stat.S_IFREG | 0o644) -> None:
            info = zipfile.ZipInfo(name, date_time=(2024, 12, 2, 10, 15, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = mode << 16
            zf.writestr(info, data)

        for i, kind in enumerate(kinds):
            while True:
                name = f"{rng.choice(FIRST)} {rng.choice(LAST)}"
                if name not in names:
                    break
                name += f" {rng.choice(LAST)}"
                if name not in names:
                    break
            names.add(name)
            pid = str(100000 + i * 7 + rng.randrange(7))
            layout = rng.choice(["4.1", "4.1", "3.x", "flat", "onlinetext"])
            base = f"{name}_{pid}_assignsubmission_file"
            folder = {"4.1": base + "/", "3.x": base + "_/", "flat": base + "_"}.get(
                layout, base + "/"
            )
            fname, src = rng.choice(pool)
            if rng.random() < 0.5:
                fname = f"{stem}.frag"
            if kind == "normal" and layout == "onlinetext":
                put(
                    f"{name}_{pid}_assignsubmission_onlinetext/onlinetext.html",
                    onlinetext_page(src),
                )
            elif kind == "normal":
                sub = rng.choice(["", "", "lab1/", "lab1/shaders/"]) if layout != "flat" else ""
                put(folder + sub + fname, src)
                if rng.random() < 0.3:
                    put(folder + "izvještaj.pdf", b"%PDF-1.4\n%\xe2\xe3\xcf\xd3\n" + bytes(200))
            elif kind == "empty":
                put(folder + fname, b"")
            elif kind == "binary":
                put(folder + fname, bytes(rng.randrange(256) for _ in range(4096)) + b"\x00")
            elif kind == "huge":
                put(folder + fname, src + b"// " + b"x" * (3 * 1024 * 1024) + b"\n")
            elif kind == "non-utf8":
                put(folder + fname, "// sjenčanje, čćđšž\n".encode("cp1250") + src)
            elif kind == "compile-error":
                put(folder + fname, src.replace(b";", b"", 3))
            elif kind == "heavy-loop":
                put(folder + fname, heavy_loop(src))
            elif kind == "pdf-only":
                put(folder + "rješenje.pdf", b"%PDF-1.4\n" + bytes(500))
            elif kind == "ambiguous":
                other = rng.choice(pool)[1]
                put(folder + "verzija1.frag", src)
                put(folder + "verzija2.frag", other + b"// v2\n")
            elif kind == "with-vertex":
                put(
                    folder + "shader.vert",
                    b"#version 330 core\nin vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n",
                )
                put(folder + fname, src)
            elif kind == "zip-slip":
                put(base + "/../../../../tmp/evil.frag", src)
            elif kind == "symlink":
                put(base + "/" + fname, b"/etc/passwd", stat.S_IFLNK | 0o777)
            elif kind == "nested":
                put(base + "/a/b/c/d/e/" + fname, src)
            elif kind == "onlinetext-empty":
                put(
                    f"{name}_{pid}_assignsubmission_onlinetext/onlinetext.html",
                    b'<!DOCTYPE html><html><head><meta charset="UTF-8"></head><body></body></html>',
                )
            counts[kind] = counts.get(kind, 0) + 1
            rows.append(
                [
                    f"Participant {pid}",
                    name,
                    f"{pid}@fer.hr",
                    "Submitted for grading",
                    "",
                    "10.00",
                    "Yes",
                    "Monday, 2 December 2024, 10:15 AM",
                    "-",
                    "",
                ]
            )
        # A participant with no submission at all: in the worksheet, not in the zip.
        rows.append(
            [
                "Participant 99999999",
                "Nema Predaje",
                "x@fer.hr",
                "No submission",
                "",
                "10.00",
                "Yes",
                "-",
                "-",
                "",
            ]
        )
    if worksheet is not None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(
            [
                "Identifier",
                "Full name",
                "Email address",
                "Status",
                "Grade",
                "Maximum Grade",
                "Grade can be changed",
                "Last modified (submission)",
                "Last modified (grade)",
                "Feedback comments",
            ]
        )
        w.writerows(rows)
        worksheet.write_text(buf.getvalue(), encoding="utf-8")
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path("moodle-300.zip"))
    ap.add_argument("--n", type=int, default=300)
    ap.add_argument(
        "--exercise", default="normal-mapping", choices=["normal-mapping", "shadow-mapping"]
    )
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--worksheet", type=Path, default=None)
    args = ap.parse_args()
    counts = build(
        args.out, n=args.n, exercise=args.exercise, seed=args.seed, worksheet=args.worksheet
    )
    size = args.out.stat().st_size
    print(
        f"{args.out}: {args.n} students, {size / 1e6:.1f} MB; "
        + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    )


if __name__ == "__main__":
    main()
