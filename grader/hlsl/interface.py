"""Planning names: which SPIR-V variable is which SPEC §2 input, uniform block or texture.

The plan renames the variables so that SPIRV-Cross prints names the rewrite can find again
(``_sg_in12``, ``_sg_ubo30``, ``_sgC41`` ...), and checks outputs and buffers on the way.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from grader.hlsl.effect import Pre, SamplerDecl, norm_semantic
from grader.hlsl.messages import CompileMessage, HlslError
from grader.hlsl.sampler_states import SamplerState
from grader.hlsl.spec import COLOR_SEMANTICS, INPUTS, OUTPUT_NAME, PREFIX, SAMPLERS, UNIFORMS
from grader.hlsl.spirv import (
    DEC_BUFFER_BLOCK,
    DEC_BUILTIN,
    OP_TYPE_IMAGE,
    OP_TYPE_SAMPLED_IMAGE,
    OP_TYPE_SAMPLER,
    SC_INPUT,
    SC_OUTPUT,
    SC_STORAGE_BUFFER,
    SC_UNIFORM,
    SC_UNIFORM_CONSTANT,
    Module,
)


@dataclass
class _Input:
    semantic: str
    spec: tuple[str, str] | None  # (SPEC name, GLSL type) or None: not in the table


@dataclass
class Plan:
    """The names given to SPIR-V variables and what each stands for."""

    names: dict[int, str] = field(default_factory=dict)
    inputs: dict[str, _Input] = field(default_factory=dict)  # placeholder -> input
    sampler_final: dict[str, str] = field(default_factory=dict)  # _sgC<id> -> final name
    texture_final: dict[int, str] = field(default_factory=dict)  # image id -> final name
    sampler_decl: dict[str, tuple[str, SamplerDecl]] = field(default_factory=dict)  # _sgC<id>
    separate_samplers: dict[int, str] = field(default_factory=dict)  # sampler id -> HLSL name
    unbound: dict[str, str] = field(default_factory=dict)  # HLSL name -> text found in GLSL
    states: dict[str, SamplerState] = field(default_factory=dict)


def _final_sampler(name: str, exercise: str, pre: Pre) -> str | None:
    """SPEC §6: the sampler's own name, else the texture its sampler_state refers to."""
    if name in SAMPLERS[exercise]:
        return name
    decl = pre.samplers.get(name)
    texture = (decl.states or {}).get("texture") if decl else None
    return texture if texture in SAMPLERS[exercise] else None


def plan_interface(module: Module, exercise: str, pre: Pre) -> Plan:
    """Choose placeholder names for SPIRV-Cross and check outputs and buffers."""
    plan = Plan()
    errors: list[CompileMessage] = []
    table = INPUTS[exercise]
    owners: set[int] = set()
    protected = {name for t in INPUTS.values() for name, _ in t.values()}
    protected |= {name for u in UNIFORMS.values() for name in u}
    protected |= {name for s in SAMPLERS.values() for name in s} | {OUTPUT_NAME}
    outputs: list[tuple[int, str]] = []
    for vid, (tid, storage) in module.variables.items():
        decorations = module.decorations.get(vid, set())
        hlsl_name = module.names.get(vid, "")
        if storage == SC_INPUT and DEC_BUILTIN not in decorations:
            semantic = norm_semantic(module.semantics.get(vid))
            placeholder = f"{PREFIX}in{vid}"
            plan.names[vid] = placeholder
            plan.inputs[placeholder] = _Input(semantic, table.get(semantic))
        elif storage == SC_OUTPUT and DEC_BUILTIN not in decorations:
            outputs.append((vid, norm_semantic(module.semantics.get(vid))))
        elif storage in (SC_UNIFORM, SC_STORAGE_BUFFER):
            block_decorations = module.decorations.get(tid, set())
            if storage == SC_STORAGE_BUFFER or DEC_BUFFER_BLOCK in block_decorations:
                errors.append(
                    CompileMessage(
                        None, f"{hlsl_name or 'a buffer'}: RW/structured buffers are not supported"
                    )
                )
                continue
            placeholder = f"{PREFIX}ubo{vid}"
            plan.names[vid] = placeholder
            protected |= {n for (sid, _), n in module.member_names.items() if sid == tid}
        elif storage == SC_UNIFORM_CONSTANT:
            op = module.types.get(tid, (0, []))[0]
            if op == OP_TYPE_SAMPLED_IMAGE:
                final = _final_sampler(hlsl_name, exercise, pre)
                if final:
                    plan.names[vid] = f"_sgC{vid}"
                    plan.sampler_final[f"_sgC{vid}"] = final
                    if hlsl_name in pre.samplers:
                        plan.sampler_decl[f"_sgC{vid}"] = (
                            hlsl_name,
                            pre.samplers[hlsl_name],
                        )
                else:
                    plan.unbound[hlsl_name] = hlsl_name
                    owners.add(vid)
            elif op == OP_TYPE_IMAGE:
                if hlsl_name in SAMPLERS[exercise]:
                    plan.names[vid] = f"_sgT{vid}"
                    plan.texture_final[vid] = hlsl_name
                else:
                    plan.unbound[hlsl_name] = f"SPIRV_Cross_Combined{hlsl_name}"
                    owners.add(vid)
            elif op == OP_TYPE_SAMPLER:
                plan.names[vid] = f"_sgS{vid}"
                plan.separate_samplers[vid] = hlsl_name
    colour = [vid for vid, semantic in outputs if semantic in COLOR_SEMANTICS or not semantic]
    others = [semantic for vid, semantic in outputs if vid not in colour]
    if others:
        hint = " (depth is written with SV_Depth)" if "DEPTH0" in others else ""
        errors.append(
            CompileMessage(
                pre.semantic_lines.get(others[0]) or pre.return_semantic_lines.get(others[0]),
                "only one float4 : COLOR0 (or SV_Target) output is graded; "
                f"remove {', '.join(others)}{hint}",
            )
        )
    elif len(colour) != 1:
        errors.append(
            CompileMessage(None, "the pixel shader must return one float4 : COLOR0 (or SV_Target)")
        )
    else:
        declared = module.glsl_type(module.variables[colour[0]][0])
        if declared != "vec4":
            errors.append(
                CompileMessage(
                    pre.return_semantic_lines.get("COLOR0")
                    or pre.return_semantic_lines.get("SV_TARGET0")
                    or pre.semantic_lines.get("COLOR0")
                    or pre.semantic_lines.get("SV_TARGET0"),
                    f"the colour output must be float4, not {hlsl_type(declared)}",
                )
            )
        plan.names[colour[0]] = OUTPUT_NAME
    if errors:
        raise HlslError(errors)
    for vid, name in module.names.items():
        if (
            vid not in plan.names
            and vid not in owners
            and (name in protected or name.startswith("_sg"))
        ):
            plan.names[vid] = f"{PREFIX}r_{name}"  # a local or function shadowing a SPEC name
    return plan


def hlsl_type(glsl_type: str) -> str:
    m = re.fullmatch(r"([iubd]?)vec([234])", glsl_type)
    if m:
        return {"": "float", "i": "int", "u": "uint", "b": "bool", "d": "double"}[m[1]] + m[2]
    m = re.fullmatch(r"mat([234])(?:x([234]))?", glsl_type)
    if m:
        return f"float{m[1]}x{m[2] or m[1]}"
    return glsl_type
