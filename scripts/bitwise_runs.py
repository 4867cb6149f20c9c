#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""The runs of scripts/bitwise_check.py: which cases, options and checkpoint/resume pairs are run.

A Job is one named configuration (a case file, its --set overrides, a rank count), made of one or
more Steps (a checkpoint run and its resume are two steps of one job). all_jobs() lists them
all; bitwise_check.py runs them and compares what they leave with the reference.
"""

from dataclasses import dataclass
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent

CASE_STEPS = 20  # steps of the case-file runs
SWEEP_STEPS = 10  # steps of the sweep runs
CHECKPOINT_STEP = 10  # checkpoint of the checkpoint/resume pairs, resumed to 2x this


# ---------------------------------------------------------------------------
# The runs
# ---------------------------------------------------------------------------


@dataclass
class Step:
    """One invocation of the binary."""

    label: str  # "" for the plain run of a case; part of the record name
    ranks: int
    case: str  # case file relative to the repository root
    sets: list  # "Subsection/Entry=value" items
    out: str = "run"  # output directory (relative to the job's directory)
    resume: str = ""  # output directory to resume from, or ""
    extra_steps: int = 0  # resume to (latest checkpoint + extra_steps) steps


@dataclass
class Job:
    """Invocations that run in order in one directory (a resume after its checkpoint)."""

    name: str  # record names are name[:label]@ranks
    steps: list
    slow: bool = False  # started first

    @property
    def ranks(self):
        return max(s.ranks for s in self.steps)

    def record_name(self, step):
        return f"{self.name}{':' + step.label if step.label else ''}@{step.ranks}"

    def record_names(self):
        return [self.record_name(s) for s in self.steps]


def case_files():
    """The case files of (a) and (b), relative to the repository root, sorted."""
    files = sorted(p.relative_to(REPO_ROOT).as_posix() for p in (REPO_ROOT / "prm").glob("*.prm"))
    for folder in ("tests", "tests/checkpoint", "tests/parallel", "tests/stability"):
        files += sorted(p.relative_to(REPO_ROOT).as_posix() for p in (REPO_ROOT / folder).glob("*.prm"))
    return files


def no_particles():
    return ["Output/Write particles=false"]


def steps_limit(n):
    return [f"Time/Maximum steps={n}"]


# ``check_checkpoint.sh failure``: a PPE that may not take enough iterations
STRICT_SOLVER = ["Pressure solver/Tolerance=1e-11", "Pressure solver/Maximum iterations=45",
                 "Pressure solver/Null space=pin"]


def checkpoint_pair(name, case, ranks, sets, resume_ranks=None, label="checkpoint"):
    """A run to CHECKPOINT_STEP with a checkpoint there, resumed to twice that (past any end time)."""
    resume_ranks = resume_ranks or ranks
    sets = sets + ["Time/End time=1000"]
    first = sets + steps_limit(CHECKPOINT_STEP) + [f"Checkpoint/Interval steps={CHECKPOINT_STEP}"]
    second = sets + steps_limit(2 * CHECKPOINT_STEP) + [f"Checkpoint/Interval steps={CHECKPOINT_STEP}"]
    resume_label = f"{label}+resume" if resume_ranks == ranks else f"{label}+resume-on-{resume_ranks}"
    return Job(name, [Step(label, ranks, case, first), Step(resume_label, resume_ranks, case, second, resume="run")])


def case_jobs():
    """(a) and (b): every case file, and the failure and checkpoint runs of the tests."""
    jobs = []
    for case in case_files():
        for n in (1, 2):
            if case == "tests/stability/plain_conformation_fails.prm":
                # the test runs it to the loss of positive definiteness (about 3400 steps)
                jobs.append(Job(case, [Step("", n, case, no_particles())], slow=True))
                continue
            jobs.append(Job(case, [Step("", n, case, steps_limit(CASE_STEPS) + no_particles())]))
            if case == "tests/checkpoint/taylor_green_failure.prm":
                jobs.append(Job(case, [
                    Step("failure", n, case, STRICT_SOLVER + ["Output/Write particles=true"]),
                    Step("failure+resume", n, case, no_particles(), resume="run", extra_steps=20),
                ]))
            elif case.startswith("tests/checkpoint/"):
                jobs.append(checkpoint_pair(case, case, n, no_particles()))
            if case == "tests/taylor_green_verlet.prm":
                # stability/taylor_green_euler_time_error: the Euler step misses the bound
                jobs.append(Job(case, [Step("Time/Scheme=euler", n, case, ["Time/Scheme=euler"])]))
            if case == "tests/poiseuille_oldroyd_b.prm":
                jobs.append(checkpoint_pair(case, case, n, no_particles()))
                jobs.append(checkpoint_pair(case, case, n, no_particles(), resume_ranks=3 - n,
                                            label="other-ranks-checkpoint"))
            if case == "tests/parallel/channel_cylinder.prm":
                jobs.append(checkpoint_pair(case, case, n, no_particles() + [
                    "Parallel/Imbalance threshold=1", "Parallel/Balance interval=5"], label="rebalance-checkpoint"))
    return jobs


# Base cases of the sweep: name -> (case file, settings of the base)
SWEEP_BASES = {
    "taylor_green": ("prm/taylor_green.prm", ["Discretisation/Particle spacing=0.02"]),
    "poiseuille_newtonian": ("prm/poiseuille_newtonian.prm", []),
    "poiseuille": ("prm/poiseuille.prm", []),
    "channel_cylinder": ("tests/parallel/channel_cylinder.prm", []),
}

# Options changed one at a time on every base case; an option whose value is
# already the base's is left out there (SWEEP_SKIP).
SWEEP_OPTIONS = [
    ["Time/Scheme=euler"],
    ["Discretisation/Laplacian=morris"],
    ["Discretisation/Laplacian=consistent"],
    ["Discretisation/Pressure Laplacian=same"],
    ["Discretisation/Pressure Laplacian=consistent"],
    ["Discretisation/Least-squares weight=kernel gradient"],
    ["Discretisation/Pair weight precision=single"],
    ["Discretisation/Kernel=wendland c2"],
    ["Discretisation/Wall curvature correction=false"],
    ["Pressure solver/Operator=matrix"],
    ["Pressure solver/Preconditioner=amg"],
    ["Pressure solver/Method=cg"],
    ["Pressure solver/Method=bicgstab"],
    ["Pressure solver/Null space=pin"],
    ["Pressure solver/Initial guess=zero"],
    ["Pressure solver/Initial guess=extrapolated"],
    ["Pressure solver/Operator precision=single"],
    ["Pressure solver/Operator precision=double"],
    ["Shifting/Enable=false"],
    ["Shifting/Diffusion=advective"],
    ["Shifting/Diffusion=fixed"],
    ["Physics/ALE velocity correction=false"],
]

# What each base case sets already (from its file), and options without meaning there
SWEEP_SKIP = {
    "taylor_green": {"Discretisation/Laplacian=morris", "Pressure solver/Method=cg",
                     "Pressure solver/Operator precision=single", "Shifting/Diffusion=fixed",
                     "Discretisation/Wall curvature correction=false"},  # no walls
    "poiseuille_newtonian": {"Discretisation/Laplacian=consistent", "Pressure solver/Method=cg",
                             "Pressure solver/Operator precision=double", "Shifting/Diffusion=advective"},
    "poiseuille": {"Discretisation/Laplacian=consistent", "Pressure solver/Method=cg",
                   "Pressure solver/Operator precision=double", "Shifting/Diffusion=advective",
                   "Discretisation/Least-squares weight=kernel gradient"},
    "channel_cylinder": {"Discretisation/Laplacian=consistent", "Pressure solver/Method=bicgstab",
                         "Pressure solver/Operator precision=double", "Shifting/Diffusion=fixed"},
}

# Viscoelastic options, on the Oldroyd-B channel (prm/poiseuille.prm)
CONSTITUTIVE_MODELS = ["newtonian", "fene-p", "fene-cr", "linear ptt", "exponential ptt", "giesekus"]
# (the channel's Waters-King reference describes Oldroyd-B only, so it is switched off for the others)
VISCOELASTIC_OPTIONS = [[f"Physics/Constitutive model={m}", "Output/Reference solution=none"]
                        for m in CONSTITUTIVE_MODELS] + [
    ["Physics/Conformation formulation=plain"],
    ["Physics/EVSS alpha=0.5"],
    ["Physics/Mirror stress=copy"],
    ["Physics/Mirror stress=reflect"],
    ["Physics/Conformation diffusivity=1e-3"],
    ["Physics/ALE conformation correction=true"],
]

# Particle output: the format, with particles written at 5 output times or so
OUTPUT_OPTIONS = {
    "taylor_green": [["Output/Write particles=true", "Output/Interval=0.005"],
                     ["Output/Write particles=true", "Output/Interval=0.005", "Output/Particle format=hdf5"]],
    "poiseuille": [["Output/Write particles=true", "Output/Interval=0.001"],
                   ["Output/Write particles=true", "Output/Interval=0.001", "Output/Particle format=hdf5"]],
}

# What the shipped cases' conjugate gradients reject (AMG, a pinned particle, a consistent
# PPE), with BiCGStab instead, on the Newtonian channel: otherwise only the channel with a
# cylinder would run these
BICGSTAB_OPTIONS = [["Pressure solver/Method=bicgstab", "Pressure solver/Preconditioner=amg"],
                    ["Pressure solver/Method=bicgstab", "Pressure solver/Null space=pin"],
                    ["Pressure solver/Method=bicgstab", "Discretisation/Pressure Laplacian=same"]]

# Load balancing, on the channel with a cylinder (imbalanced on 2 ranks)
PARALLEL_OPTIONS = [["Parallel/Load balancing=false"],
                    ["Parallel/Imbalance threshold=1", "Parallel/Balance interval=3"]]


def sweep_jobs():
    """(c): one option (set) changed at a time on the base cases."""
    jobs = []
    for base, (case, base_sets) in SWEEP_BASES.items():
        variants = [o for o in SWEEP_OPTIONS if o[0] not in SWEEP_SKIP[base]]
        if base == "poiseuille":
            variants += VISCOELASTIC_OPTIONS
        if base == "poiseuille_newtonian":
            variants += BICGSTAB_OPTIONS
        if base == "channel_cylinder":
            variants += PARALLEL_OPTIONS
        variants += OUTPUT_OPTIONS.get(base, [])
        for option in variants:
            writes = any(o == "Output/Write particles=true" for o in option)
            sets = base_sets + steps_limit(SWEEP_STEPS) + ([] if writes else no_particles()) + option
            for n in (1, 2):
                jobs.append(Job(f"sweep:{base}:{','.join(option)}", [Step("", n, case, sets)]))
    return jobs


def all_jobs():
    jobs = case_jobs() + sweep_jobs()
    names = [n for j in jobs for n in j.record_names()]
    assert len(names) == len(set(names)), "run names must be unique"
    return jobs
