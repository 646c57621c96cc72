"""Known mistakes the student's renders resemble (the library under ``scenes/*/mistakes``).

Each known mistake, and each pair of them made at once, is rendered once, small
(DIAGNOSIS_SIZE), and kept on disk; a student's small renders are compared with all of them at
once (one array operation). A mistake is named when the student is much nearer to it than to
any reference and it explains a failed check; two are named, each with its own fix, when the
student is much nearer still to the pair made at once than to either alone.

When the pictures as rendered name nothing, they are compared once more with the student's own
weights fitted out: constants of the student's own (``0.7 * diff``, a light colour or strength
typed in, a halved light) scale the terms of every known picture alike and so hid the mistake
made besides them. Each candidate's full render is fitted as a sum of its own terms (ambient,
diffuse, specular; for shadow mapping ambient and the rest), each with a gain per colour
channel within FIT_GAIN: a term left out (the ambient, the highlight) is not a weight, so no
gain may remove it.

A check that failed on its own and that no named mistake explains gets its own mistakes
compared on the render of its feature alone (FEATURES: normal_map's diffuse term), so that a
deviation elsewhere does not hide the mistake in it.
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
from grader.shaders import strip_comments
from grader.tone import ToneCurve

#: Which isolation variants the distances use: the full image, and for normal mapping the
#: diffuse-only and specular-only renders, so a diffuse bug and a specular bug are told apart.
VARIANTS = {
    "normal-mapping": ("full", "diffuse", "specular"),
    "shadow-mapping": ("full",),
}
#: The renders that split a candidate's full render into its terms for the fitted comparison:
#: normal mapping's ambient, diffuse - ambient and specular; shadow mapping's ambient and
#: full - ambient (the light that shadows take away).
TERMS = {
    "normal-mapping": ("ambient", "diffuse", "specular"),
    "shadow-mapping": ("ambient",),
}
#: The render that shows one check's feature alone (one variant, less another): when that
#: check failed on its own and no mistake named explains it, its known mistakes are compared on
#: that render alone, so that a deviation elsewhere (a highlight tinted by the texture, a light
#: colour of the student's own on the ambient) does not hide a mistake in this feature. Not the
#: highlight: a highlight the texture darkens is nearer no highlight than the reference's, so
#: "the specular term is missing" would be named beside the pow() that makes it (RenderMonkey's
#: specular map); the specular check measures its uniforms directly instead.
FEATURES: dict[str, dict[str, tuple[str, str | None]]] = {
    "normal-mapping": {"normal_map": ("diffuse", "ambient")},
    "shadow-mapping": {},
}
#: A fitted term's gain per channel: a constant of the student's own within these factors of
#: the uniform's value is their own weight; outside, a term is missing or another one.
FIT_GAIN = (0.4, 2.5)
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
#: A second mistake is moot beside a first when making it too changes the first's picture by
#: less than this share of what it changes alone (a view vector at the origin where there is no
#: highlight at all): both cannot be the student's, so only one is named. Measured: the moot
#: combinations change 0.000-0.003 of their own effect, every other one 0.24 or more.
MOOT = 0.05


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
        self.features = FEATURES[scene.exercise]
        less = tuple(m for _, m in self.features.values() if m)
        #: the student's renders: those compared, and those a feature's render subtracts
        self.student_variants = tuple(dict.fromkeys(self.variants + less))
        rendered = tuple(dict.fromkeys(self.variants + TERMS[scene.exercise] + less))
        self.rendered = rendered
        self.keys = [(v, p.name) for p in canonical for v in rendered]
        if stored is not None:
            names, stack, cover_stack = stored.diagnosis()
            self.cover = cover_stack  # the evidence's own: another driver may cover a pixel more
        else:
            analysis = renderer.analysis_program()
            cover = {p.name: renderer.render(analysis, p)[..., 3] > 0.5 for p in canonical}
            self.cover = np.stack([cover[k[1]] for k in self.keys])  # (renders, h, w)
        # weight of each covered pixel: 1 / (its render's covered pixels x renders x channels),
        # over the renders the plain distance compares (the terms' renders weigh nothing there)
        plain = np.array([k[0] in self.variants for k in self.keys])
        per_render = np.maximum(self.cover.sum(axis=(1, 2)), 1) * int(plain.sum()) * 3
        share = (plain / per_render).astype(np.float32)
        self.weights = np.broadcast_to(share[:, None, None], self.cover.shape)[self.cover]
        # where each render's pixels lie along the stack's pixel axis, by variant (the
        # variants of one pose cover the same pixels, in the same order)
        ends = np.cumsum(self.cover.sum(axis=(1, 2)))
        spans = {
            k: np.arange(e - n, e)
            for k, e, n in zip(self.keys, ends, self.cover.sum(axis=(1, 2)), strict=True)
        }
        self.at = {v: np.concatenate([spans[(v, p.name)] for p in canonical]) for v in rendered}
        full_px = self.cover[[i for i, k in enumerate(self.keys) if k[0] == "full"]]
        per_pose = np.maximum(full_px.sum(axis=(1, 2)), 1) * len(canonical) * 3
        self.full_weights = (np.ones(full_px.shape, np.float32) / per_pose[:, None, None])[full_px]
        #: (sets, covered pixels, 3), float16 as rendered: the disk cache holds it packed, so
        #: a cold process reads one array instead of stacking 90 render sets (0.6 s)
        if stored is not None:
            self.names, self.stack = names, stack
        else:
            cache = paths.cache_dir() / f"diagnosis-{scene.exercise}-{key}.sga"
            self.names, self.stack = self._packed(cache)
        self.index = {n: i for i, n in enumerate(self.names)}
        self._term_stack: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._pair_of = {
            frozenset((p.first.id, p.second.id)): f"pair:{p.id}"
            for p in self.pairs
            if f"pair:{p.id}" in self.index
        }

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
                self.r, prog, self.scene, self.canonical, variants=self.rendered, stress=False
            )
            sets[name] = RenderSet({k: v[..., :3].astype(np.float16) for k, v in renders.items()})
            self.r.release_program(prog)
        return sets

    def student(self, prepared: Prepared, tone: ToneCurve | None = None) -> np.ndarray:
        """The student's small renders as the stack holds the known ones, with their output
        curve ``tone`` undone, as it is for the checks."""
        prog = self.r.program(prepared.glsl)
        try:
            student = render_set(
                self.r,
                prog,
                self.scene,
                self.canonical,
                d3d=prepared.d3d,
                variants=self.student_variants,
                stress=False,
                samplers=prepared.sampler_states,
            )
        finally:
            self.r.release_program(prog)
        if tone is not None:
            student = tone.undo(student)
        blank = np.zeros((*self.cover.shape[1:], 3), np.float32)  # not rendered: not compared
        return np.asarray(
            np.stack(
                [metrics.finite(student[k])[..., :3] if k in student else blank for k in self.keys]
            )[self.cover]
        )

    def distances(self, mine: np.ndarray, *, fitted: bool = False) -> dict[str, float]:
        """Mean absolute difference over covered pixels, per known set (mistakes, references;
        pairs only of the PAIRS_OF nearest mistakes, or with one of the PAIRS_WITH nearest: a
        pair's two mistakes each explain part of the picture, so at least one is near on its
        own, and comparing all pairs took 0.3 s). ``fitted``: of the full renders with the
        student's own gains fitted out (see the module doc)."""
        measure = self._fitted if fitted else self._distances
        singles = [n for n in self.names if not n.startswith("pair:")]
        dist = measure(mine, singles)
        near = sorted((n for n in singles if not n.startswith("reference:")), key=dist.__getitem__)
        close, lead = set(near[:PAIRS_OF]), set(near[:PAIRS_WITH])
        wanted = [
            f"pair:{p.id}"
            for p in self.pairs
            if ({p.first.id, p.second.id} <= close or {p.first.id, p.second.id} & lead)
            and f"pair:{p.id}" in self.index
        ]
        return dist | measure(mine, wanted)

    def _distances(self, mine: np.ndarray, names: list[str]) -> dict[str, float]:
        if not names:
            return {}
        rows = [self.index[n] for n in names]
        dist = np.abs(self.stack[rows] - mine[None]).sum(axis=-1) @ self.weights
        return {n: float(d) for n, d in zip(names, dist, strict=True)}

    def feature_distances(self, mine: np.ndarray, check: str) -> dict[str, float]:
        """Mean absolute difference of the render that shows ``check``'s feature alone
        (FEATURES), per known single set."""
        variant, less = self.features[check]
        at = self.at[variant]
        w = self.weights[at] / max(float(self.weights[at].sum()), 1e-12)
        names = [n for n in self.names if not n.startswith("pair:")]
        rows = np.array([self.index[n] for n in names])
        # only the pixels compared are copied out of the stack, not every render of each set
        theirs = self.stack[np.ix_(rows, at)].astype(np.float32)
        own = mine[at].astype(np.float32)
        if less is not None:
            theirs -= self.stack[np.ix_(rows, self.at[less])]
            own = own - mine[self.at[less]]
        dist = np.abs(theirs - own[None]).sum(axis=-1) @ w
        return {n: float(d) for n, d in zip(names, dist, strict=True)}

    def _fitted(self, mine: np.ndarray, names: list[str]) -> dict[str, float]:
        """Known sets' distances from the student's full renders once each term's gain per
        channel (FIT_GAIN) is fitted: least squares, clipped, and never worse than the gains
        of one (the plain full-render distance)."""
        if not names:
            return {}
        rows = [self.index[n] for n in names]
        y = mine[self.at["full"]].astype(np.float32)  # (pixels, 3)
        w = self.full_weights
        f, t, tw = (x[rows] for x in self._terms())
        yw = np.ascontiguousarray((y * np.sqrt(w)[:, None]).T)  # (channels, pixels)
        gram = tw @ tw.transpose(0, 1, 3, 2)  # (sets, channels, terms, terms)
        rhs = (tw @ yw[None, :, :, None])[..., 0]  # (sets, channels, terms)
        eye = np.eye(t.shape[2], dtype=np.float32) * 1e-7
        gain = np.clip(np.linalg.solve(gram + eye, rhs[..., None])[..., 0], *FIT_GAIN)
        model = (gain[:, :, None, :] @ t)[:, :, 0, :]  # (sets, channels, pixels)
        fit = np.abs(model - y.T[None]).sum(axis=1) @ w
        one = np.abs(f - y[None]).sum(axis=-1) @ w
        return {n: float(min(d1, d2)) for n, d1, d2 in zip(names, fit, one, strict=True)}

    def _terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The known sets' full renders (sets, pixels, 3), their terms as (sets, channels,
        terms, pixels) and the terms weighed by the root of each pixel's weight, made once per
        Diagnoser (student-independent: 0.3 s to lay out)."""
        if self._term_stack is None:

            def take(v: str) -> np.ndarray:
                return self.stack[:, self.at[v]].astype(np.float32)

            f, a = take("full"), take("ambient")
            if self.scene.exercise == "normal-mapping":
                terms = [a, take("diffuse") - a, take("specular")]
            else:
                terms = [a, f - a]
            t = np.empty((len(self.names), 3, len(terms), f.shape[1]), np.float32)
            for k, term in enumerate(terms):
                t[:, :, k, :] = term.transpose(0, 2, 1)
            self._term_stack = (f, t, t * np.sqrt(self.full_weights).astype(np.float32))
        return self._term_stack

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
        found: frozenset[str] = frozenset(),
        refuted: frozenset[str] = frozenset(),
    ) -> list[Diagnosis]:
        """``passed``: the checks the student passed. A known mistake fails every check its
        header lists, so one whose check passed cannot be the student's ("the lighting still
        uses the vertex normal" beside a passed normal_map), however near its picture.
        ``found``: the mistakes a check measured directly; each may be one of a pair (its
        picture is part of the student's), never the one named to explain ``failed``.
        ``refuted``: the mistakes whose premise a check measured false (no highlight, beside
        a highlight the specular check found): never named."""
        mine = self.student(prepared, tone)
        dist = self.distances(mine)
        code = strip_comments(prepared.glsl)
        usable = [
            m
            for m in self.mistakes
            if (not m.language or m.language == language)
            and not set(m.checks) & passed
            and m.fits(code)  # one whose premise the code lacks cannot be the student's
            and m.id not in refuted
        ]
        named = self._select(dist, failed, language, usable, code, found)
        if not named and "image_match" in failed:
            # constants of the student's own may hide a mistake made besides them (not when
            # the whole picture matches a reference: then nothing is wrong but the weights)
            fitted = self.distances(mine, fitted=True)
            named = self._select(fitted, failed, language, usable, code, found)
        for check in self.features:
            if len(named) >= MAX_NAMED or check not in failed:
                continue
            if any(check in d.checks for d in named):
                continue
            have = {d.id for d in named}
            of_it = [m for m in usable if check in m.checks and m.id not in have]
            named += self._select(
                self.feature_distances(mine, check), {check}, language, of_it, code
            )[: MAX_NAMED - len(named)]
        return named

    def _select(
        self,
        dist: dict[str, float],
        failed: set[str],
        language: str,
        usable: list[Mistake],
        code: str = "",
        measured: frozenset[str] = frozenset(),
    ) -> list[Diagnosis]:
        d_ref = min(d for n, d in dist.items() if n.startswith("reference:"))
        # a mistake explains a check of its own that failed, not only the whole picture's
        # summary (its feature checks not measured: a cone that is 0 everywhere also looks
        # like a scene all in shadow)
        own = failed - {"image_match"}
        found: list[tuple[float, Mistake]] = []
        for m in usable:
            d = dist[m.id]
            if d < NEARER_THAN_REFERENCE * d_ref and own & set(m.checks):
                found.append((d, m))
        found.sort(key=lambda x: x[0])
        two = self._pair(dist, d_ref, failed, language, usable, measured)
        if two:
            return two
        if not found:
            return []
        best = found[0][0]
        named: list[tuple[float, Mistake]] = []
        for d, m in found:
            if d > NEAR_BEST * best + 1e-6:
                break
            moot = next((i for i, (_, k) in enumerate(named) if self.moot(k, m)), None)
            if moot is None:
                named.append((d, m))
            elif self.moot(m, named[moot][1]) and m.fits(code) > named[moot][1].fits(code):
                # the pictures cannot tell the two apart: the one whose premise the code
                # shows (no highlight has no view vector to be wrong)
                named[moot] = (d, m)
        return [_diagnosis(m, language, d, d_ref) for d, m in named][:MAX_NAMED]

    def moot(self, first: Mistake, second: Mistake) -> bool:
        """Whether making ``second`` besides ``first`` leaves ``first``'s picture (MOOT)."""
        pair = self._pair_of.get(frozenset((first.id, second.id)))
        if pair is None:  # never made together (one line): nothing says they exclude
            return False
        ref = next(n for n in self.names if n.startswith("reference:"))
        return self._between(pair, first.id) < MOOT * self._between(second.id, ref)

    def _between(self, a: str, b: str) -> float:
        """The plain distance between two known sets."""
        diff = self.stack[self.index[a]].astype(np.float32) - self.stack[self.index[b]]
        return float(np.abs(diff).sum(axis=-1) @ self.weights)

    def _pair(
        self,
        dist: dict[str, float],
        d_ref: float,
        failed: set[str],
        language: str,
        usable: list[Mistake],
        measured: frozenset[str] = frozenset(),
    ) -> list[Diagnosis]:
        """Both mistakes of the nearest pair, when it is much nearer than either alone and each
        explains a failed check besides image_match (a mistake that explains nothing failed
        would name a fix for code that works) or was measured directly (``measured``; not both)."""
        ok = {m.id for m in usable}
        own = failed - {"image_match"}

        def explains(p: Pair) -> bool:
            one, two = (bool(own & set(m.checks)) or m.id in measured for m in (p.first, p.second))
            return one and two and not {p.first.id, p.second.id} <= measured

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
