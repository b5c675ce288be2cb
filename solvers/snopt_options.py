"""SNOPT's options and the type each takes (SNOPT 7.7 user's guide, section 7.7; the names as
its print file's parameter listing spells them out).

Drake hands SNOPT an int through snSeti, a float through snSetr and a string through snSet,
which parses "name value" as text, and SNOPT takes what it can of a mismatch (2.5 for an
integer option sets 2, "abc" sets 0) without a word: the types are checked before any trial.
"""
from __future__ import annotations

INTEGER = (
    "Major iterations limit", "Minor iterations limit", "Iterations limit",
    "Derivative option", "Derivative level", "Verify level", "Scale option",
    "Print frequency", "Summary frequency", "Major print level", "Minor print level",
    "Print level", "Hessian updates", "Hessian frequency", "Hessian flush",
    "Reduced Hessian dimension", "Superbasics limit", "New superbasics limit",
    "Elastic mode", "Elastic objective", "Check frequency", "Expand frequency",
    "Factorization frequency", "Save frequency", "Partial price", "Proximal point method",
    "Crash option", "Objective row", "Timing level", "Debug level", "Print file",
    "Summary file", "Backup basis file", "Dump file", "Insert file", "Load file",
    "New basis file", "Old basis file", "Punch file", "Solution file",
    "Start objective check at column", "Stop objective check at column",
    "Start constraint check at column", "Stop constraint check at column",
    "LU partial pivoting", "LU rook pivoting", "LU complete pivoting",
    "LU diagonal pivoting",
)
REAL = (
    "Major feasibility tolerance", "Major optimality tolerance",
    "Minor feasibility tolerance", "Minor optimality tolerance", "Feasibility tolerance",
    "Optimality tolerance", "Linesearch tolerance", "Function precision",
    "Difference interval", "Central difference interval", "Major step limit",
    "Unbounded objective value", "Unbounded step size", "Infinite bound size",
    "Infinite bound", "Elastic weight", "Penalty parameter", "Violation limit",
    "LU factor tolerance", "LU update tolerance", "LU singularity tolerance",
    "LU swap tolerance", "Pivot tolerance", "Scale tolerance", "Crash tolerance",
    "Time limit", "Lower bound", "Upper bound",
)
STRING = ("QPSolver", "Solution", "System information", "Sticky parameters")

TYPES: dict[str, str] = {**{k: "integer" for k in INTEGER}, **{k: "real" for k in REAL},
                         **{k: "string" for k in STRING}}
