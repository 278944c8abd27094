"""``trackdamage fit``: fit a Kriging surrogate to columns of a CSV and save it as JSON."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from . import app


@app.command()
def fit(
    data: Path = typer.Argument(..., metavar="DATA.csv", help="CSV file with a header row; lines starting with # are comments."),
    x: str = typer.Option(..., "--x", help="Input columns, comma-separated, e.g. flat_length_mm,speed_kmh."),
    y: str = typer.Option(..., "--y", help="Response column, e.g. q_AW."),
    out: Path = typer.Option(..., "--out", help="Model file to write (JSON)."),
    mode: str = typer.Option("ml", "--mode", help="How theta is found: ml (likelihood, L-BFGS-B) or dace (boxmin)."),
    log: bool = typer.Option(False, "--log", help="Fit log(y) (y > 0); predictions are the log-normal median."),
    regression: str = typer.Option("constant", "--regression", help="constant, linear or quadratic."),
    correlation: str = typer.Option("gauss", "--correlation", help="gauss, exp, matern32 or matern52."),
    noise: Optional[str] = typer.Option(
        None, "--noise",
        help="homoscedastic (estimate one noise variance by ML), or a COLUMN: noise variance of each y "
             "(COLUMN_ci95: a 95 percent half-width, converted with the n_replicates column; COLUMN_sd: a replicate "
             "standard deviation, variance of the mean = sd^2/n_replicates). Needs --mode ml.",
    ),
) -> None:
    """Fit a Kriging surrogate y(x) to a CSV and write it to --out (JSON)."""
    from ..errors import InputError
    from ..paper import check_unique_points, read_samples_csv
    from ..surrogate import Kriging

    x_cols = [c.strip() for c in x.split(",") if c.strip()]
    if not x_cols:
        raise InputError(f"--x names no column: {x!r}")
    y_col = y.strip()
    if y_col in x_cols:
        raise InputError(f"column {y_col} is given both as --x and as --y")
    noise_col = None if noise is None or noise.strip() == "homoscedastic" else noise.strip()
    extra_cols = [] if noise_col is None else [noise_col] + (
        ["n_replicates"] if noise_col.endswith(("_ci95", "_sd")) else [])
    if noise_col in x_cols or noise_col == y_col:
        raise InputError(f"--noise column {noise_col} is also an --x or --y column")
    frame = read_samples_csv(data, [*x_cols, y_col, *extra_cols])
    X = frame[x_cols]
    if noise is None:
        check_unique_points(X)
    variance = None if noise_col is None else noise_variance_column(frame, noise_col)
    model = Kriging(regression=regression, correlation=correlation, mode=mode, log_response=log,
                    noise="homoscedastic" if noise is not None and noise_col is None else None)
    model.fit(X, frame[y_col], noise_variance=variance)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        model.save_json(out)
    except OSError as exc:
        raise InputError(f"cannot write model {str(out)!r}: {exc.strerror}") from None
    # leave-one-out is undefined when the points only just determine the regression (n == number of terms)
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        loo = model.loo()
    if np.isfinite(loo["rmse"]) and np.isfinite(loo["q2"]):
        loo_text = f"LOO rmse {loo['rmse']:.4g}, q2 {loo['q2']:.4f}"
    else:
        loo_text = "LOO undefined (too few points beyond the regression terms)"
    theta = ", ".join(f"{n}={t:.4g}" for n, t in zip(x_cols, model.theta_))
    noise_text = ""
    if noise is not None:
        noise_text = f"; noise variance mean {float(np.mean(model.noise_variance_)):.4g}"
        if noise_col is None:
            noise_text += f" (nugget {model.noise_level_:.4g} of the process variance)"
    typer.echo(f"fitted {y_col} on {len(frame)} points ({mode}): theta {theta}{noise_text}; {loo_text}; "
               f"written to {out}")


def noise_variance_column(frame, column: str) -> np.ndarray:
    """The noise variance of each response from a CSV column (campaign table.csv conventions).

    ``<key>_ci95`` is the half-width h of a 95 % Student-t interval of a mean of n = ``n_replicates`` runs, so the
    variance of the mean is (h / t_{0.975, n-1})²; ``<key>_sd`` is the replicate standard deviation s, variance of the
    mean s²/n; any other column is taken as the variance itself (units of y squared).

    Parameters
    ----------
    frame : pandas.DataFrame
        The CSV table.
    column : str
        A ``<key>_ci95`` or ``<key>_sd`` column (the response's unit).

    Returns
    -------
    numpy.ndarray
        Noise variance per row (the response's unit squared).
    """
    from ..campaign.table import t_quantile
    from ..errors import InputError

    v = frame[column].to_numpy(dtype=float)
    if column.endswith(("_ci95", "_sd")):
        n = frame["n_replicates"].to_numpy(dtype=float)
        if np.any(n < 2) or np.any(n != np.round(n)):
            raise InputError(f"--noise {column}: n_replicates must be an integer >= 2 in every row, got {n.min():g}")
        if column.endswith("_ci95"):
            return (v / np.array([t_quantile(int(k)) for k in n])) ** 2
        return v**2 / n
    return v
