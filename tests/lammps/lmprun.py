"""Runs LAMMPS input decks through build/lmp for the tests (serial or with mpirun)."""

import os
import shutil
import subprocess
from pathlib import Path

LMP = os.environ.get("CDEM_LMP", str(Path(__file__).resolve().parents[2] / "build" / "lmp"))
PLUGIN = os.environ.get("CDEM_PLUGIN", str(Path(LMP).with_name("concreteplugin.so")))
MPIRUN = os.environ.get("CDEM_MPIRUN") or shutil.which("mpirun") or "mpirun"


class LammpsError(RuntimeError):
    """A deck that LAMMPS stopped with an error; .log holds what it printed."""

    def __init__(self, message, log):
        super().__init__(message)
        self.log = log


def run_deck(deck, workdir, nprocs=1, variables=None, timeout=600, extra_args=()):
    """Writes deck into workdir/in.deck, runs it, returns the log text.

    Raises LammpsError (with the output) when LAMMPS exits with an error.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.deck").write_text(deck)
    cmd = [LMP, "-in", "in.deck", "-log", "log.lammps", "-nocite"]
    for name, value in (variables or {}).items():
        cmd += ["-var", name, str(value)]
    cmd += list(extra_args)
    if nprocs > 1:
        cmd = [MPIRUN, "--oversubscribe", "-np", str(nprocs)] + cmd
        if os.geteuid() == 0:
            cmd.insert(1, "--allow-run-as-root")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout,
                          env=env)
    out = proc.stdout + proc.stderr
    if proc.returncode != 0 or "ERROR" in out:
        raise LammpsError(f"LAMMPS failed (exit {proc.returncode}) in {workdir}:\n{out[-3000:]}",
                          out)
    return out
