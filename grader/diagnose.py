"""Known mistakes the student's renders resemble (the library under ``scenes/*/mistakes``).

Each known mistake, and each pair of them made at once, is rendered once, small
(DIAGNOSIS_SIZE), and kept on disk; a student's small renders are compared with all of them at
once (one array operation). A mistake is named when the student is much nearer to it than to
any reference and it explains a failed check; two are named, each with its own fix, when the
student is much nearer still to the pair made at once than to either alone.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from grader import arraystore, metrics, paths
from grader.checks import RenderSet
from grader.errors import ConfigError
from grader.evidence import Store
from grader.frontend import Prepared
from grader.mistakes import Mistake, Pair, pairs
from grader.references import reference_files, render_set
from grader.render import Renderer, ShaderBuildError
from grader.report.model import Diagnosis
from grader.scene import Pose, Scene
from grader.tone import ToneCurve

#: Which isolation variants the distances use: the full image, and for normal mapping the
#: diffuse-only and specular-only renders, so a diffuse bug and a specular bug are told apart.
VARIANTS = {
    "normal-mapping": ("full", "diffuse", "specular"),
    "shadow-mapping": ("full",),
}
#: A mistake is named when it is this much nearer than the nearest reference ...
NEARER_THAN_REFERENCE = 0.6
#: ... and within this factor of the nearest mistake (several may explain one picture).
NEAR_BEST = 1.25
MAX_NAMED = 3
#: Two mistakes are named together when their pair is this much nearer than the nearest one
#: alone (a second mistake that changes little of the picture is not worth naming).
PAIR_NEARER = 0.7
#: Pairs are compared among this many nearest single mistakes ...
PAIRS_OF = 5
#: ... and every pair with one of this many nearest: a mistake that changes much of the
#: picture (a transposed TBN) hides the second one, which alone may be far (a flipped green).
PAIRS_WITH = 2


class Diagnoser:
    """The known mistakes of one exercise, rendered, ready to compare."""

    def __init__(
        self,
        renderer: Renderer,
        scene: Scene,
        canonical: tuple[Pose, ...],
        mistakes: tuple[Mistake, ...],
        *,
        key: str,
        stored: Store | None = None,
    ) -> None:
        """``stored``: a kit's evidence, which holds the renders in place of the sources."""
        self.r = renderer
        self.scene = scene
        self.canonical = canonical
        self.mistakes = mistakes
        self.pairs: tuple[Pair, ...] = stored.pairs(mistakes) if stored else pairs(mistakes)
        self.variants = VARIANTS[scene.exercise]
        self.keys = [(v, p.name) for p in canonical for v in self.variants]
        if stored is not None:
            names, stack, cover_stack = stored.diagnosis()
            self.cover = cover_stack  # the evidence's own: another driver may cover a pixel more
        else:
            analysis = renderer.analysis_program()
            cover = {p.name: renderer.render(analysis, p)[..., 3] > 0.5 for p in canonical}
            self.cover = np.stack([cover[k[1]] for k in self.keys])  # (renders, h, w)
        # weight of each covered pixel: 1 / (its render's covered pixels x renders x channels)
        per_render = np.maximum(self.cover.sum(axis=(1, 2)), 1) * len(self.keys) * 3
        self.weights = (np.ones(self.cover.shape, np.float32) / per_render[:, None, None])[
            self.cover
        ]
        #: (sets, covered pixels, 3), float16 as rendered: the disk cache holds it packed, so
        #: a cold process reads one array instead of stacking 90 render sets (0.6 s)
        if stored is not None:
            self.names, self.stack = names, stack
        else:
            cache = paths.cache_dir() / f"diagnosis-{scene.exercise}-{key}.sga"
            self.names, self.stack = self._packed(cache)
        self.index = {n: i for i, n in enumerate(self.names)}

    def _packed(self, cache: Path) -> tuple[list[str], np.ndarray]:
        data = arraystore.load(cache)
        if data is not None and {"names", "stack"} <= data.keys():
            try:
                names = json.loads(data["names"].tobytes())
            except ValueError:
                names = None
            stack = data["stack"]
            if (
                isinstance(names, list)
                and stack.shape == (len(names), int(self.cover.sum()), 3)
                and stack.dtype == np.float16
            ):
                return [str(n) for n in names], stack
        sets = self._render_all()
        names = list(sets)
        stack = np.stack([np.stack([sets[n][k] for k in self.keys])[self.cover] for n in names])
        blob = np.frombuffer(json.dumps(names).encode(), dtype=np.uint8)
        arraystore.save(cache, {"names": blob, "stack": stack})
        return names, stack

    def _render_all(self) -> dict[str, RenderSet]:
        sources = {
            f"reference:{n}": f.read_text(encoding="utf-8")
            for n, f in reference_files(self.scene.exercise).items()
        }
        sources |= {m.id: m.source for m in self.mistakes}
        sources |= {f"pair:{p.id}": p.source for p in self.pairs}
        sets: dict[str, RenderSet] = {}
        for name, src in sources.items():
            try:
                prog = self.r.program(src)
            except ShaderBuildError as exc:
                if name.startswith("pair:"):  # two changes that do not fit together: no pair
                    continue
                raise ConfigError(  # a known mistake that does not build: our data
                    f"known mistake {name!r} does not build: {exc.log[:200]}"
                ) from None
            renders = render_set(
                self.r, prog, self.scene, self.canonical, variants=self.variants, stress=False
            )
            sets[name] = RenderSet({k: v[..., :3].astype(np.float16) for k, v in renders.items()})
            self.r.release_program(prog)
        return sets

    def distances(self, prepared: Prepared, tone: ToneCurve | None = None) -> dict[str, float]:
        """Mean absolute difference over covered pixels, per known set (mistakes, references;
        pairs only of the PAIRS_OF nearest mistakes, or with one of the PAIRS_WITH nearest: a
        pair's two mistakes each explain part of the picture, so at least one is near on its
        own, and comparing all pairs took 0.3 s). The student's output curve ``tone`` is undone
        first, as it is for the checks."""
        prog = self.r.program(prepared.glsl)
        try:
            student = render_set(
                self.r,
                prog,
                self.scene,
                self.canonical,
                d3d=prepared.d3d,
                variants=self.variants,
                stress=False,
                samplers=prepared.sampler_states,
            )
        finally:
            self.r.release_program(prog)
        if tone is not None:
            student = tone.undo(student)
        mine = np.stack([metrics.finite(student[k])[..., :3] for k in self.keys])[self.cover]
        singles = [n for n in self.names if not n.startswith("pair:")]
        dist = self._distances(mine, singles)
        near = sorted((n for n in singles if not n.startswith("reference:")), key=dist.__getitem__)
        close, lead = set(near[:PAIRS_OF]), set(near[:PAIRS_WITH])
        wanted = [
            f"pair:{p.id}"
            for p in self.pairs
            if ({p.first.id, p.second.id} <= close or {p.first.id, p.second.id} & lead)
            and f"pair:{p.id}" in self.index
        ]
        return dist | self._distances(mine, wanted)

    def _distances(self, mine: np.ndarray, names: list[str]) -> dict[str, float]:
        if not names:
            return {}
        rows = [self.index[n] for n in names]
        dist = np.abs(self.stack[rows] - mine[None]).sum(axis=-1) @ self.weights
        return {n: float(d) for n, d in zip(names, dist, strict=True)}

    def named(self, mistake_id: str, language: str) -> list[Diagnosis]:
        """One known mistake by name (the unchanged template is known without measuring)."""
        return [_diagnosis(m, language, 0.0, 0.0) for m in self.mistakes if m.id == mistake_id][:1]

    def diagnose(
        self,
        prepared: Prepared,
        failed: set[str],
        language: str,
        *,
        tone: ToneCurve | None = None,
        passed: frozenset[str] = frozenset(),
    ) -> list[Diagnosis]:
        """``passed``: the checks the student passed. A known mistake fails every check its
        header lists, so one whose check passed cannot be the student's ("the lighting still
        uses the vertex normal" beside a passed normal_map), however near its picture."""
        dist = self.distances(prepared, tone)
        d_ref = min(d for n, d in dist.items() if n.startswith("reference:"))
        usable = [
            m
            for m in self.mistakes
            if (not m.language or m.language == language) and not set(m.checks) & passed
        ]
        found: list[tuple[float, Mistake]] = []
        for m in usable:
            d = dist[m.id]
            if d < NEARER_THAN_REFERENCE * d_ref and failed & set(m.checks):
                found.append((d, m))
        found.sort(key=lambda x: x[0])
        two = self._pair(dist, d_ref, failed, language, usable)
        if two:
            return two
        if not found:
            return []
        best = found[0][0]
        return [
            _diagnosis(m, language, d, d_ref) for d, m in found if d <= NEAR_BEST * best + 1e-6
        ][:MAX_NAMED]

    def _pair(
        self,
        dist: dict[str, float],
        d_ref: float,
        failed: set[str],
        language: str,
        usable: list[Mistake],
    ) -> list[Diagnosis]:
        """Both mistakes of the nearest pair, when it is much nearer than either alone and each
        explains a failed check besides image_match (a mistake that explains nothing failed
        would name a fix for code that works)."""
        ok = {m.id for m in usable}
        own = failed - {"image_match"}

        def explains(p: Pair) -> bool:
            return bool(own & set(p.first.checks)) and bool(own & set(p.second.checks))

        candidates = [
            (dist[f"pair:{p.id}"], p)
            for p in self.pairs
            if f"pair:{p.id}" in dist and p.first.id in ok and p.second.id in ok and explains(p)
        ]
        if not candidates or not usable:
            return []
        d, p = min(candidates, key=lambda x: x[0])
        single = min(dist[m.id] for m in usable)
        if d >= NEARER_THAN_REFERENCE * d_ref or d >= PAIR_NEARER * single:
            return []
        return [_diagnosis(m, language, d, d_ref) for m in (p.first, p.second)]


def _diagnosis(m: Mistake, language: str, d: float, d_ref: float) -> Diagnosis:
    hlsl = language == "hlsl"
    return Diagnosis(
        id=m.id,
        title=(m.title_hlsl or m.title) if hlsl else m.title,
        hint=(m.hint_hlsl or m.hint) if hlsl else m.hint,
        checks=tuple(m.checks),
        distance=round(d, 5),
        reference_distance=round(d_ref, 5),
    )


__all__ = ["VARIANTS", "Diagnoser"]
