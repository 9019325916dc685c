"""Command line: arguments and exit codes only (the reporter prints, the library computes).

Exit codes: 0 ok, 1 a check failed (``check --strict`` with warnings), 2 bad input, 3 a run diverged.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from shipsim.errors import EXIT_BAD_INPUT, EXIT_DIVERGED, EXIT_FAIL, EXIT_OK, InputError

app = typer.Typer(add_completion=False, no_args_is_help=False, pretty_exceptions_enable=False,
                  help="shipsim — 3-DOF ship manoeuvring simulator (SNAME axes, SI inside, degrees at the edges).")

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SHIP = "dtmb5512"
DEFAULT_MANOEUVRE = "turning_circle_35_stbd"


def _resolve(arg: str, folder: str) -> Path:
    """A path as given, or a bundled name ('mariner' → ships/mariner.yaml)."""
    p = Path(arg)
    if p.is_file():
        return p
    for cand in (Path(folder) / f"{arg}.yaml", ROOT / folder / f"{arg}.yaml", ROOT / folder / arg):
        if cand.is_file():
            return cand
    return p  # the loader reports 'file not found' with the name as given


def _fail(exc: InputError) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _console(stderr: bool = False):
    from rich.console import Console

    return Console(stderr=stderr)


@app.command()
def run(ship: str = typer.Argument(DEFAULT_SHIP, help="Ship file, or a bundled ship name."),
        manoeuvre: str = typer.Argument(DEFAULT_MANOEUVRE, help="Manoeuvre file, or a bundled name."),
        dt: Optional[float] = typer.Option(None, "--dt", help="Integration step [s] (default: the ship's rule)."),
        out: Optional[Path] = typer.Option(None, "--out", help="Output folder (default results/<ship>/<manoeuvre>/)."),
        as_json: bool = typer.Option(False, "--json", help="Print the figures as one JSON object on stdout."),
        no_files: bool = typer.Option(False, "--no-files", help="Write no CSV files.")):
    """Simulate a manoeuvre and print its figures; write timeseries.csv and metrics.csv."""
    from shipsim import lint as lint_mod
    from shipsim import report, simulate
    from shipsim.io import load_manoeuvre, load_ship

    if dt is not None and not dt > 0:
        _fail(InputError("must be a positive step [s]", source="--dt", value=dt))
    try:
        the_ship, spec = load_ship(_resolve(ship, "ships"))
        man = load_manoeuvre(_resolve(manoeuvre, "manoeuvres"))
    except InputError as exc:
        _fail(exc)
    err = _console(stderr=True)
    for f in lint_mod.lint(the_ship, spec):
        if f.level in ("error", "warning"):
            err.print(f"[yellow]lint {f.level}[/] {f.term}: {f.reason}")
    result = simulate.run(the_ship, man, dt=dt)
    if as_json:
        report.print_json(report.run_json(result))
    else:
        report.print_run(result, the_ship, _console())
    if result.diverged:
        if not as_json:
            err.print("[bold red]diverged:[/] no figures written")
        raise typer.Exit(EXIT_DIVERGED)
    if not no_files:
        folder = out or Path("results") / the_ship.name / man.name
        paths = report.write_run_files(result, folder)
        if not as_json:
            _console().print(f"[dim]wrote {', '.join(str(p) for p in paths)}[/]")
    raise typer.Exit(EXIT_OK)


@app.command()
def check(ship: str = typer.Argument(..., help="Ship file, or a bundled ship name."),
          strict: bool = typer.Option(False, "--strict", help="Exit 1 when there are warnings."),
          as_json: bool = typer.Option(False, "--json", help="Findings as JSON.")):
    """Lint a ship's derivative set: symmetry, signs, levers, mass, stability index."""
    from shipsim import lint as lint_mod
    from shipsim import report
    from shipsim.io import load_ship

    try:
        the_ship, spec = load_ship(_resolve(ship, "ships"))
    except InputError as exc:
        _fail(exc)
    findings = lint_mod.lint(the_ship, spec)
    if as_json:
        report.print_json(report.clean_json({"ship": the_ship.name, "findings": [f.to_dict() for f in findings]}))
    else:
        report.print_findings(the_ship, findings, _console())
    levels = {f.level for f in findings}
    if "error" in levels:
        raise typer.Exit(EXIT_BAD_INPUT)
    if strict and "warning" in levels:
        raise typer.Exit(EXIT_FAIL)
    raise typer.Exit(EXIT_OK)


@app.command()
def estimate(L: float = typer.Option(..., "--L", help="Length between perpendiculars [m]."),
             B: float = typer.Option(..., "--B", help="Beam [m]."),
             T: float = typer.Option(..., "--T", help="Draft [m]."),
             CB: float = typer.Option(..., "--CB", help="Block coefficient [-]."),
             basis: str = typer.Option("LT", "--basis", help="LT (IIHR) or L2 (SNAME prime I)."),
             rho: float = typer.Option(1025.0, "--rho", help="Water density [kg/m³] (for the surge added mass)."),
             displacement: Optional[float] = typer.Option(None, "--displacement",
                                                          help="Displacement volume [m³] (default C_B·L·B·T).")):
    """Empirical linear derivatives and added masses (Clarke 1983, Söding 1982) as a YAML snippet."""
    from shipsim import estimate as est

    try:
        e = est.estimate(L=L, B=B, T=T, C_B=CB, basis=basis, displacement=displacement)
    except InputError as exc:
        _fail(exc)
    typer.echo(est.to_yaml_snippet(e))
    raise typer.Exit(EXIT_OK)


def main(argv: List[str] | None = None) -> int:
    """Console-script entry point; returns the exit code (usage errors exit 2, as bad input)."""
    try:
        app(args=argv, prog_name="shipsim")
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (EXIT_OK if code is None else EXIT_FAIL)
    return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
