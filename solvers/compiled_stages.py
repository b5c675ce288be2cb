"""The derivatives of an NLP built from copies of one stage (NlpProblem.stages), assembled from
that stage's compiled derivatives: the solver setting `derivatives: compiled_stages`.

CasADi's own derivatives of the arm's NLP are evaluated by its SX virtual machine, about 12 ms
an IPOPT iteration, most of it the Hessian; compiling the whole expanded problem makes tens of
megabytes of C that gcc does not finish. One stage's constraints, Jacobian, gradient and
Lagrangian Hessian (upper triangle) are generated as C, compiled once with gcc -O1
(`STC_CIP_GCC_OPT` names another level: the tests use -O0, 7x faster to compile, 4x slower to
run) and kept in a cache directory named by the hash of the source and the compiler
(`STC_CIP_COMPILED_DIR`, default `.cache/compiled` in the project), so a condition compiles
once on a machine. The whole problem's `jac_g`, `grad_f`, `hess_lag` and `nlp_g` (the nlpsol
options and cache entry that replace CasADi's own) map the stage functions over the copies and
scatter their nonzeros into the problem's patterns with constant sparse matrices (the Hessian's
overlapping entries, a state shared by two stages, are summed).
The rows and the cost in no stage (boundary conditions) keep CasADi's symbolic derivatives.
The functions take the parameters followed by the objective's scale factor, as
solvers.casadi_nlp passes them.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from functools import lru_cache
from pathlib import Path
from typing import Literal

import casadi as ca
import numpy as np
from pydantic import Field

from solvers.problems import NlpProblem, StageBlock
from solvers.settings import Setting

CACHE_ENV = "STC_CIP_COMPILED_DIR"
OPT_ENV = "STC_CIP_GCC_OPT"
_FUNCTIONS: dict[str, dict[str, ca.Function]] = {}


def _one_compilation(config) -> None:
    if getattr(config, "jit", False) and config.derivatives == "compiled_stages":
        raise ValueError("jit and derivatives: compiled_stages both compile the problem; "
                         "choose one")


DERIVATIVES = Setting("derivatives", Literal["symbolic", "compiled_stages"], Field(
    "symbolic", description="'compiled_stages' assembles the problem's derivatives from one "
    "stage's, compiled (solvers.compiled_stages)"), check=_one_compilation)


def gcc_flags() -> tuple[str, ...]:
    return (os.environ.get(OPT_ENV, "-O1"), "-shared", "-fPIC")


def cache_dir() -> Path:
    default = Path(__file__).resolve().parents[1] / ".cache" / "compiled"
    return Path(os.environ.get(CACHE_ENV, default))


@lru_cache(maxsize=1)
def _compiler() -> str:
    gcc = shutil.which("gcc")
    if gcc is None:
        raise RuntimeError("derivatives: compiled_stages needs gcc on the PATH "
                           "(apt-get install gcc), or derivatives: symbolic")
    return subprocess.run([gcc, "-dumpfullversion"], capture_output=True, text=True,
                          check=True).stdout.strip()


def _stage_functions(block: StageBlock, i: int) -> list[ca.Function]:
    """The stage's g, (g, dg/dz), (f, df/dz) and triu(d2(lam_f f + lam_g'g)/dz2)."""
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", block.g.shape[0])
    hess = ca.triu(ca.hessian(lam_f * block.f + ca.dot(lam_g, block.g), block.z)[0])
    return [ca.Function(f"stage{i}_g", [block.z, block.p], [block.g]),
            ca.Function(f"stage{i}_jac", [block.z, block.p], [block.g, ca.jacobian(block.g, block.z)]),
            ca.Function(f"stage{i}_grad", [block.z, block.p], [block.f, ca.gradient(block.f, block.z)]),
            ca.Function(f"stage{i}_hess", [block.z, block.p, lam_f, lam_g], [hess])]


def compile_stages(problem: NlpProblem) -> dict[str, ca.Function]:
    """The stage functions of every block, compiled (or taken from the cache), by name."""
    if problem.stages is None:
        raise ValueError("derivatives: compiled_stages needs a problem built from a stage "
                         "template (NlpBuilder.repeat); this formulation builds none")
    functions = [f for i, b in enumerate(problem.stages.blocks) for f in _stage_functions(b, i)]
    with tempfile.TemporaryDirectory(prefix="stc_cip_stages_") as tmp:
        source = Path(tmp) / "stages.c"
        gen = ca.CodeGenerator(source.name, {"with_header": False})
        for f in functions:
            gen.add(f)
        gen.generate(tmp + os.sep)
        text = source.read_bytes()
        flags = gcc_flags()
        digest = hashlib.sha256(text + repr((flags, _compiler())).encode()).hexdigest()[:24]
        library = cache_dir() / f"stages_{digest}.so"
        if not library.exists():
            library.parent.mkdir(parents=True, exist_ok=True)
            print(f"compiling one stage's derivatives ({len(text) / 1e6:.1f} MB of C, gcc "
                  f"{' '.join(flags)}); kept in {library.parent}", file=sys.stderr, flush=True)
            partial = Path(tmp) / library.name
            subprocess.run(["gcc", *flags, str(source), "-o", str(partial), "-lm"], check=True)
            os.replace(partial, library)  # atomic: a concurrent compile never sees half a file
    return {f.name(): ca.external(f.name(), str(library)) for f in functions}


def _scatter(n_out: int, targets: np.ndarray) -> ca.DM:
    """The 0/1 matrix summing entry e of a stacked vector into entry targets[e] of n_out."""
    return ca.DM(ca.Sparsity.triplet(n_out, targets.size, targets.tolist(),
                                     list(range(targets.size))), 1.0)


def _triplets(sp: ca.Sparsity) -> tuple[np.ndarray, np.ndarray]:
    rows, cols = sp.get_triplet()
    return np.array(rows, int), np.array(cols, int)


def derivative_functions(problem: NlpProblem) -> dict[str, ca.Function]:
    """nlpsol's `grad_f`, `jac_g` and `hess_lag` for `problem`, from its compiled stages;
    built once per problem structure."""
    key = problem.structure_key
    if key in _FUNCTIONS:
        return _FUNCTIONS[key]
    compiled = compile_stages(problem)
    nw, ng, n_p = problem.w.shape[0], problem.g.shape[0], problem.p.shape[0]
    w, p_all = ca.MX.sym("w", nw), ca.MX.sym("p", n_p + 1)
    p, scale = p_all[:n_p], p_all[n_p]
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    blocks = problem.stages.blocks
    in_blocks = np.concatenate([b.g_rows.ravel() for b in blocks])
    rest_rows = np.setdiff1d(np.arange(ng), in_blocks)
    g_rest = problem.g[rest_rows.tolist()]
    f_rest = problem.stages.rest_cost
    lam_rest, lam_f_sx = ca.SX.sym("lam_rest", rest_rows.size), ca.SX.sym("lam_f")
    rest_g = ca.Function("rest_g", [problem.w, problem.p], [g_rest])
    rest_jac = ca.Function("rest_jac", [problem.w, problem.p],
                           [g_rest, ca.jacobian(g_rest, problem.w)])
    rest_grad = ca.Function("rest_grad", [problem.w, problem.p],
                            [f_rest, ca.gradient(f_rest, problem.w)])
    rest_hess = ca.Function("rest_hess", [problem.w, problem.p, lam_f_sx, lam_rest], [ca.triu(
        ca.hessian(lam_f_sx * f_rest + ca.dot(lam_rest, g_rest), problem.w)[0])])
    g_r, jac_r = rest_jac(w, p)
    f_r, grad_r = rest_grad(w, p)
    hess_r = rest_hess(w, p, scale * lam_f, lam_g[rest_rows.tolist()])
    g_parts, g_only, g_order = [g_r], [rest_g(w, p)], [rest_rows]
    rr, rc = _triplets(rest_jac.sparsity_out(1))
    jac_vals, jac_rows, jac_cols = [jac_r.nz[:]], [rest_rows[rr]], [rc]
    f_val, grad_vals, grad_targets = f_r, [grad_r.nz[:]], [_triplets(rest_grad.sparsity_out(1))[0]]
    hess_vals, (hr, hc) = [hess_r.nz[:]], _triplets(rest_hess.sparsity_out(0))
    hess_rows, hess_cols = [hr], [hc]
    for i, block in enumerate(blocks):
        copies = block.w_index.shape[0]
        z = ca.horzcat(*[w[idx.tolist()] for idx in block.w_index])
        lam = ca.horzcat(*[lam_g[rows.tolist()] for rows in block.g_rows])
        g_k, jac_k = compiled[f"stage{i}_jac"].map(copies)(z, p)
        f_k, grad_k = compiled[f"stage{i}_grad"].map(copies)(z, p)
        hess_k = compiled[f"stage{i}_hess"].map(copies)(z, p, scale * lam_f, lam)
        g_parts.append(ca.vec(g_k))
        g_only.append(ca.vec(compiled[f"stage{i}_g"].map(copies)(z, p)))
        g_order.append(block.g_rows.ravel())
        jr, jc = _triplets(compiled[f"stage{i}_jac"].sparsity_out(1))
        jac_vals.append(jac_k.nz[:])
        jac_rows += [rows[jr] for rows in block.g_rows]
        jac_cols += [idx[jc] for idx in block.w_index]
        f_val += ca.sum2(f_k)
        gr, _ = _triplets(compiled[f"stage{i}_grad"].sparsity_out(1))
        grad_vals.append(grad_k.nz[:])
        grad_targets += [idx[gr] for idx in block.w_index]
        sr, sc = _triplets(compiled[f"stage{i}_hess"].sparsity_out(0))
        hess_vals.append(hess_k.nz[:])
        hess_rows += [idx[sr] for idx in block.w_index]
        hess_cols += [idx[sc] for idx in block.w_index]
    order = np.argsort(np.concatenate(g_order)).tolist()
    g = ca.vertcat(*g_parts)[order]
    jac = _assemble(ng, nw, jac_vals, np.concatenate(jac_rows), np.concatenate(jac_cols))
    grad = ca.mtimes(_scatter(nw, np.concatenate(grad_targets)), ca.vertcat(*grad_vals))
    rows, cols = np.concatenate(hess_rows), np.concatenate(hess_cols)
    hess = _assemble(nw, nw, hess_vals, np.minimum(rows, cols), np.maximum(rows, cols))
    _FUNCTIONS[key] = {
        "jac_g": ca.Function("nlp_jac_g", [w, p_all], [g, jac], ["x", "p"], ["g", "jac_g_x"]),
        "grad_f": ca.Function("nlp_grad_f", [w, p_all], [scale * f_val, scale * grad],
                              ["x", "p"], ["f", "grad_f_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [w, p_all, lam_f, lam_g], [hess],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
        # the constraints alone, which IPOPT evaluates at every trial point (CasADi's virtual
        # machine took 12% of a Table 1 solve on them); nlpsol takes it from its cache
        "cache": {"nlp_g": ca.Function("nlp_g", [w, p_all], [ca.vertcat(*g_only)[order]],
                                       ["x", "p"], ["g"])}}
    return _FUNCTIONS[key]


def _assemble(n_rows: int, n_cols: int, values: list, rows: np.ndarray,
              cols: np.ndarray) -> ca.MX:
    """The sparse (n_rows, n_cols) matrix with entries `values` (MX nonzero vectors, stacked)
    at (rows, cols), repeated positions summed."""
    positions, target = np.unique(cols * n_rows + rows, return_inverse=True)  # column-major
    pattern = ca.Sparsity.triplet(n_rows, n_cols, (positions % n_rows).tolist(),
                                  (positions // n_rows).tolist())
    return ca.MX(pattern, ca.mtimes(_scatter(positions.size, target), ca.vertcat(*values)))


def cached_functions(problem: NlpProblem) -> dict[str, dict[str, ca.Function]]:
    """The same derivatives for the nlpsol plugins without `grad_f`, `jac_g` and `hess_lag`
    options (Fatrop), as their function cache (option `cache`, by the names they look up),
    with the outputs they take: nlp_grad_f the gradient alone, nlp_jac_g as above, and
    nlp_hess_l the Lagrangian's gradient and its full symmetric Hessian."""
    fns = derivative_functions(problem)
    nw, ng, n_p = problem.w.shape[0], problem.g.shape[0], problem.p.shape[0]
    w, p = ca.MX.sym("w", nw), ca.MX.sym("p", n_p + 1)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    _, grad = fns["grad_f"](w, p)
    _, jac = fns["jac_g"](w, p)
    upper = fns["hess_lag"](w, p, lam_f, lam_g)
    hess = upper + upper.T - ca.diag(ca.diag(upper))
    return {"cache": {
        **fns["cache"],
        "nlp_grad_f": ca.Function("nlp_grad_f", [w, p], [grad], ["x", "p"], ["grad_f_x"]),
        "nlp_jac_g": fns["jac_g"],
        "nlp_hess_l": ca.Function("nlp_hess_l", [w, p, lam_f, lam_g],
                                  [lam_f * grad + ca.mtimes(jac.T, lam_g), hess],
                                  ["x", "p", "lam_f", "lam_g"],
                                  ["grad_gamma_x", "hess_gamma_x_x"])}}
