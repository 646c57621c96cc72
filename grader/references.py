"""Renders that do not depend on the student: references, template, G-buffers.

They depend only on our own files, the settings and the driver, so they are made once per
process and kept on disk under a key that covers all three: a cold ``check`` reads them instead
of compiling and rendering the references again.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from grader import arraystore, limits, paths
from grader.checks import RenderSet
from grader.errors import ConfigError
from grader.evidence import Store
from grader.render import Program, Renderer
from grader.scene import Pose, Reading, Scene


def reference_files(exercise: str) -> dict[str, Path]:
    """reference_shaders/<exercise>*.frag by short name (blinn, phong; lab for shadows)."""
    stem = exercise.replace("-", "_")
    found = {}
    for f in sorted(paths.REFERENCES.glob(f"{stem}*.frag")):
        name = f.stem[len(stem) :].strip("_") or "lab"
        found[name] = f
    return found


READING_MARK = re.compile(r"^(\s*)(.*?)\s*//\s*(reading|analysis)\s+([\w-]+):\s*(.*?)\s*$")
#: The analyses a reference file may mark (``// analysis <name>: <code>``): the first
#: reference rendered with that line is a G-buffer of the right normal's values. "lambert":
#: its n.l unclamped (the checks see the reference's clamped one in its renders); "depth":
#: the depth the lab's shadow test compares, viewPosLight.z / xMaxDepth.
ANALYSES = ("lambert", "depth")


def reading_source(text: str, reading: str, *, file: Path, kind: str = "reading") -> str:
    """A reference's source as a reading (or an analysis) sees it: each line marked
    ``<code>  // reading <name>: <other code>`` holds <other code> instead."""
    out, found = [], False
    for line in text.splitlines():
        m = READING_MARK.match(line)
        if m and m.group(3) == kind and m.group(4) == reading:
            out.append(m.group(1) + m.group(5))
            found = True
        else:
            out.append(line)
    if not found:
        raise ConfigError(f"{file}: no line is marked '// {kind} {reading}: <code>'")
    return "\n".join(out) + "\n"


def marked_analyses(text: str) -> set[str]:
    return {
        m.group(4)
        for line in text.splitlines()
        if (m := READING_MARK.match(line)) and m.group(3) == "analysis"
    }


def template_file(exercise: str, language: str = "glsl") -> Path:
    """The exercise's template: the GLSL fragment shader, or for HLSL the lab's effect file."""
    suffix = ".fx" if language == "hlsl" else ".frag"
    return paths.TEMPLATES / f"{exercise.replace('-', '_')}{suffix}"


def render_set(
    r: Renderer,
    prog: Program,
    scene: Scene,
    canonical: Iterable[Pose],
    *,
    d3d: bool = False,
    variants: tuple[str, ...] | None = None,
    stress: bool = True,
    samplers: dict[str, Any] | None = None,
    texture_filter: str = "",
) -> RenderSet:
    """One shader at every (variant, pose) the checks look at: the one render loop."""
    jobs = [(pose, variants or tuple(scene.variants)) for pose in canonical]
    if stress:
        jobs += [(pose, scene.stress_variants) for pose in scene.select("stress")]
    out = RenderSet()
    for pose, names in jobs:
        for v in names:
            out[(v, pose.name)] = r.render(
                prog,
                pose,
                overrides=scene.variants[v],
                d3d=d3d,
                shadow_map=scene.shadow_maps.get(v, "scene"),
                samplers=samplers,
                texture_filter=texture_filter,
            )
    return out


@dataclass
class Fixed:
    """The student-independent evidence of one Grader."""

    refs: dict[str, RenderSet]
    template: RenderSet
    #: the references as each correct reading renders them, by name ("blinn" + reading)
    readings: dict[str, RenderSet]
    gbuffer: dict[str, np.ndarray]  # pose name -> analysis.frag output
    #: analysis name (ANALYSES) -> pose name -> the first reference rendered with that line
    analyses: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    #: CPU seconds the first reference's render set took here (the time limit's unit)
    reference_cpu: float | None = None
    #: values the checks derive from the above (masks, reference shading), kept across students
    derived: dict[tuple[Any, ...], Any] = field(default_factory=dict)
    #: how many of ``derived`` the disk cache holds (loaded or last saved)
    derived_saved: int = 0


#: Where the reference's cost is kept among the cached render sets.
COST = ("cpu", "reference")


def make_fixed(
    r: Renderer,
    scene: Scene,
    canonical: tuple[Pose, ...],
    exercise: str,
    *,
    key: str,
    stored: Store | None = None,
) -> Fixed:
    """From the disk cache when its key matches, else rendered (and cached). ``stored``: a
    kit's evidence in place of the references' sources; the template is rendered live (its
    source is in the kit), by the driver that renders the student."""
    cache = paths.cache_dir() / f"references-{exercise}-{key}.sga"
    sets = load_sets(cache)
    if sets is None or not {"gbuffer", "template", "cost"} <= sets.keys():
        sets = stored.sets() if stored is not None else _render_references(r, scene, canonical)
        prog = r.own_program(template_file(exercise))
        sets["template"] = render_set(r, prog, scene, canonical)
        r.release_program(prog)
        save_sets(cache, sets)
    fixed = _fixed(sets)
    fixed.derived.update(arraystore.load_tree(derived_file(exercise, key)) or {})
    fixed.derived_saved = len(fixed.derived)
    return fixed


def derived_file(exercise: str, key: str) -> Path:
    return paths.cache_dir() / f"derived-{exercise}-{key}.sga"


def save_derived(fixed: Fixed, exercise: str, key: str) -> None:
    """Keep what the checks derived for the next process when it grew (a cold ``check`` then
    skips the checks' student-independent analysis: 0.3 s of normal mapping's)."""
    if len(fixed.derived) > fixed.derived_saved:
        # up to 250 MB, and quicker to derive again than the renders: no older versions kept
        arraystore.save_tree(derived_file(exercise, key), fixed.derived, keep=0)
        fixed.derived_saved = len(fixed.derived)


def _render_references(
    r: Renderer, scene: Scene, canonical: tuple[Pose, ...]
) -> dict[str, RenderSet]:
    """The references and their readings, with the first one's cost, and the G-buffers."""
    sets: dict[str, RenderSet] = {}
    for name, f in reference_files(scene.exercise).items():
        prog = r.own_program(f)
        t = limits.cpu_seconds()
        sets[f"reference:{name}"] = render_set(r, prog, scene, canonical)
        sets.setdefault("cost", RenderSet({COST: np.array([limits.cpu_seconds() - t])}))
        r.release_program(prog)
        for reading in scene.readings:
            text = f.read_text(encoding="utf-8")
            prog = (
                r.own_program(f, text=reading_source(text, reading.name, file=f))
                if reading.edit
                else r.own_program(f)
            )
            sets[f"reading:{reading_name(name, reading)}"] = render_set(
                r, prog, scene, canonical, texture_filter=reading.filter
            )
            r.release_program(prog)
    analysis = r.analysis_program()
    sets["gbuffer"] = RenderSet({("g", p.name): r.render(analysis, p) for p in scene.poses})
    first = next(iter(reference_files(scene.exercise).values()))
    text = first.read_text(encoding="utf-8")
    for name in sorted(marked_analyses(text)):
        if name not in ANALYSES:
            raise ConfigError(f"{first}: unknown analysis {name!r} (known: {', '.join(ANALYSES)})")
        prog = r.own_program(first, text=reading_source(text, name, file=first, kind="analysis"))
        sets[f"analysis:{name}"] = RenderSet(
            {("g", p.name): r.render(prog, p)[..., 0].copy() for p in scene.poses}
        )
        r.release_program(prog)
    return sets


def _fixed(sets: dict[str, RenderSet]) -> Fixed:
    return Fixed(
        refs={k.split(":", 1)[1]: v for k, v in sets.items() if k.startswith("reference:")},
        template=sets["template"],
        readings={k.split(":", 1)[1]: v for k, v in sets.items() if k.startswith("reading:")},
        gbuffer={pose: img for (_, pose), img in sets["gbuffer"].items()},
        analyses={
            name[len("analysis:") :]: {pose: img for (_, pose), img in rs.items()}
            for name, rs in sets.items()
            if name.startswith("analysis:")
        },
        reference_cpu=float(sets["cost"][COST].reshape(-1)[0]),
    )


def reading_name(reference: str, reading: Reading) -> str:
    """How messages name a reference under a reading: "blinn, the decoded normal not
    re-normalised"."""
    return f"{reference}, {reading.title}"


def load_sets(path: Path) -> dict[str, RenderSet] | None:
    """Render sets from our own cache file (plain arrays only: never a pickle)."""
    data = arraystore.load(path)
    if data is None:
        return None
    sets: dict[str, RenderSet] = {}
    for key, a in data.items():
        parts = key.split("|")
        if len(parts) != 3:
            return None  # not a file of ours
        name, variant, pose = parts
        sets.setdefault(name, RenderSet())[(variant, pose)] = a
    return sets


def save_sets(path: Path, sets: dict[str, RenderSet]) -> None:
    """A cache that cannot be written only costs time (see arraystore)."""
    arraystore.save(path, {f"{n}|{v}|{p}": a for n, rs in sets.items() for (v, p), a in rs.items()})
