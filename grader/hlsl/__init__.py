"""HLSL submissions: translate a Direct3D pixel shader into the GLSL interface of SPEC §2.

Why a translator and not a second grading path: once an HLSL file is GLSL with SPEC §2's names,
the rest of the grader (vertex shaders, uniforms, checks) treats it like any GLSL submission, so
HLSL and GLSL versions of one solution get the same scores.

The road, each step with real tools (SPEC §6), each part a module of this package::

    source.fx ──▶ effect.preprocess ──▶ tools.glslang ──▶ tools.validate ──▶ spirv.Module
                  (blank effect parts)   (HLSL → SPIR-V)   (spirv-val)        (read SPIR-V)
                                                                                  │
    Translation ◀── rewrite.rewrite ◀── tools.spirv_cross ◀── interface.plan_interface
                    (SPEC §2 decls)     (SPIR-V → GLSL)       (rename, check)

1. ``effect.preprocess``: blank out what glslang does not take from D3D9/D3D10 effect files
   (``texture`` declarations, ``sampler_state`` initialisers, technique/pass blocks, state
   objects, ``register``/``packoffset``), replacing characters by spaces so that every line and
   column stays where the student wrote it; collect the sampler states, the technique's entry
   point and the globals' default values on the way (``effect.choose_entry`` picks the entry).
2. ``tools.glslang``: ``glslangValidator -D -V --hlsl-dx9-compatible -fhlsl_functionality1``:
   HLSL -> SPIR-V, with the semantics kept as UserSemantic decorations. ``tools.validate``
   (``spirv-val``) then, because glslang can silently emit invalid SPIR-V.
3. ``interface.plan_interface``: read the SPIR-V (``spirv.Module``: variables, types, semantics,
   names) and rename its variables so that SPIRV-Cross prints names we can find again
   (``_sg_in12``, ``_sg_ubo30``, ``_sgC41`` ...).
4. ``tools.spirv_cross``: ``spirv-cross --version 330``: SPIR-V -> GLSL.
5. ``rewrite.rewrite``: replace SPIRV-Cross's declarations by SPEC §2's: inputs by semantic with
   the table's names and types, uniform blocks flattened into plain uniforms, (combined)
   samplers named after the texture, one ``out vec4 fragColor``; ``sampler_states`` turns the
   D3D sampler states into the grader's.

Beside the road: ``detect`` (is a file HLSL?), ``spec`` (SPEC's tables), ``messages`` (what the
student is told, with the student's own line numbers).
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from grader.errors import EnvironmentProblem
from grader.hlsl.detect import looks_like_hlsl
from grader.hlsl.effect import (
    Pre,
    bind_arguments,
    choose_entry,
    drop_helper_uniforms,
    no_entry_message,
    preprocess,
    rewrite_intrinsics,
)
from grader.hlsl.interface import plan_interface
from grader.hlsl.messages import CompileMessage, HlslError
from grader.hlsl.rewrite import rewrite
from grader.hlsl.sampler_states import AddressMode, FilterMode, SamplerState
from grader.hlsl.spec import INPUTS, OUTPUT_NAME, SAMPLERS, TILED, UNIFORMS
from grader.hlsl.spirv import Module
from grader.hlsl.tools import (
    TIMEOUT_SECONDS,
    glslang,
    missing_tools,
    safe_filename,
    spirv_cross,
    validate,
)

__all__ = [
    "INPUTS",
    "OUTPUT_NAME",
    "SAMPLERS",
    "TIMEOUT_SECONDS",
    "UNIFORMS",
    "AddressMode",
    "CompileMessage",
    "FilterMode",
    "HlslError",
    "SamplerState",
    "Translation",
    "looks_like_hlsl",
    "missing_tools",
    "translate",
]


@dataclass(frozen=True)
class Translation:
    """A translated submission: ``glsl`` satisfies SPEC §2 and is graded like any GLSL file."""

    glsl: str
    entry: str
    sampler_states: dict[str, SamplerState]
    warnings: tuple[str, ...]
    seconds: float
    #: which function was graded and why (every report says it)
    entry_note: str = ""


#: The textures the templates name for the grader's samplers (``Texture = <diffuseTex>``).
TEMPLATE_TEXTURES = {"diffuseMap": "diffuseTex", "normalMap": "normalTex", "shadowMap": "shadowTex"}
#: D3D9 sampler types: their sampler_state names the texture they read.
_D3D9_SAMPLERS = {"sampler", "sampler1d", "sampler2d", "sampler3d", "samplercube"}


def _check_samplers(pre: Pre, entry: str) -> None:
    """A D3D9 sampler whose sampler_state names no texture reads none in Direct3D: an error
    naming the sampler (grading it with whichever texture would make the grade a guess)."""
    from grader.hlsl.effect import samplers_used

    used = samplers_used(pre, entry, tuple(pre.samplers))
    problems = []
    for name in used:
        decl = pre.samplers[name]
        if (
            decl.type in _D3D9_SAMPLERS
            and decl.states is not None
            and not decl.states.get("texture")
        ):
            texture = TEMPLATE_TEXTURES.get(name)
            fix = (
                f"add 'Texture = <{texture}>;' as the template has it"
                if texture
                else "add 'Texture = <NAME>;' naming the texture it reads"
            )
            problems.append(
                CompileMessage(
                    decl.line,
                    f"the sampler_state of {name} names no texture, so it reads none: {fix}",
                )
            )
    if problems:
        raise HlslError(problems)


def translate(
    source: str,
    *,
    exercise: str,
    entry: str | None = None,
    filename: str = "submission.fx",
) -> Translation:
    """Translate one HLSL submission; raise HlslError with the student's line numbers."""
    started = time.perf_counter()
    if exercise not in INPUTS:
        raise ValueError(f"unknown exercise {exercise!r}; expected one of {', '.join(INPUTS)}")
    problem = missing_tools()
    if problem:
        raise EnvironmentProblem(problem)
    pre = preprocess(source.replace("\r\n", "\n").replace("\r", "\n"))
    if pre.errors:
        raise HlslError(pre.errors)
    warnings: list[str] = []
    choice = choose_entry(pre, entry, SAMPLERS[exercise])
    entry_name = choice.entry
    _check_samplers(pre, entry_name)
    text = drop_helper_uniforms(pre.text, pre, entry_name)
    fn = pre.defs.get(entry_name)
    if fn is not None:
        text = bind_arguments(text, fn, choice.args, warnings, choice.line)
    text = rewrite_intrinsics(text, pre)

    with tempfile.TemporaryDirectory(prefix="shader-grader-hlsl-") as tmp:
        src = Path(tmp) / safe_filename(filename)
        spv, glslang_warnings = glslang(
            text, entry_name, src, no_entry_message(entry_name, pre, choice.line)
        )
        warnings += glslang_warnings
        validate(spv)
        module = Module.parse(spv.read_bytes())
        plan = plan_interface(module, exercise, pre)
        glsl = spirv_cross(module.with_names(plan.names), Path(tmp) / "renamed.spv")
    out = rewrite(glsl, plan, exercise, pre, warnings)  # fills plan.states
    for name, state in plan.states.items():
        if name in TILED[exercise] and state.address != "wrap":
            warnings.append(
                f"{name}'s sampler_state sets its address mode to {state.address}, but the "
                "scene repeats that texture across the floor and walls: there they show its "
                "edge stretched (as Direct3D would draw them); AddressU/AddressV = Wrap, as in "
                "the template, repeats it"
            )
    return Translation(
        glsl=out,
        entry=entry_name,
        sampler_states=dict(plan.states),
        warnings=tuple(dict.fromkeys(warnings)),
        seconds=time.perf_counter() - started,
        entry_note=choice.note,
    )
