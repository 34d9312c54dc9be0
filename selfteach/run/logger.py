"""Where a run's metrics go: JSON lines, TensorBoard event files and a console progress line."""

from __future__ import annotations

import math
from pathlib import Path

from .files import METRICS_FILE, metrics_text, write_metrics

__all__ = ["RunLogger", "progress_line", "headline"]


def progress_line(record: dict) -> str:
    """One line per selection step, for the console."""
    return (
        f"s={record['step']:4d}  |D|={record['train/size']:4d}  |C|={record['search/candidates']:4d}  "
        f"labelled={record['search/labelled']:5d}  h={record['net/hidden']:4d}  T={record['net/weight_updates']:.2e}  "
        f"E={record['train/error']:8.3f}  G={record['grid/G']:.3f}  "
        f"{headline(record, 'grid/', 'offgrid/')}  t={record['time/wall']:6.1f}s"
    )


def headline(values: dict, grid: str = "grid/", offgrid: str = "offgrid/") -> str:
    """The task's own error in one phrase: an arm's position error, a classifier's accuracy, else the value error."""
    for key, label, fmt in (
        ("position_error_mm", "pos", "{:6.1f}mm"),
        ("accuracy", "acc", "{:.3f}"),
        ("value_error", "err", "{:.4g}"),
    ):
        if grid + key in values:
            return (
                f"{label}={fmt.format(values[grid + key])}  off-grid={fmt.format(values.get(offgrid + key, math.nan))}"
            )
    return ""


class RunLogger:
    """Writes each step's metrics as a JSON line and as TensorBoard scalars (tags ``train/…``, ``grid/…``).

    The learner never sees this object: the script passes its ``log`` method as the step callback.
    """

    def __init__(
        self,
        run_dir: str | Path,
        tensorboard: bool = True,
        console: bool = True,
        append: bool = False,
        purge_step: int | None = None,
    ) -> None:
        self.run_dir = Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.console = console
        self._jsonl = open(self.run_dir / METRICS_FILE, "a" if append else "w")
        self._writer = None
        if tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            # purge_step (resume): TensorBoard hides what an interrupted run logged at and after it.
            self._writer = SummaryWriter(log_dir=str(self.run_dir / "tb"), purge_step=purge_step)

    def log(self, record: dict) -> None:
        self._jsonl.write(metrics_text([record]))
        self._jsonl.flush()
        if self._writer is not None:
            step = record["step"]
            for key, value in record.items():
                if (
                    key != "step" and isinstance(value, (int, float)) and not isinstance(value, bool) and value == value
                ):  # NaN: a step without evaluation (logging.eval_every) draws no point
                    self._writer.add_scalar(key, value, step)
            self._writer.flush()
        if self.console:
            print(progress_line(record), flush=True)

    def rewind(self, records: list[dict]) -> None:
        """metrics.jsonl holds ``records`` alone from now on: a run rolled back to its last checkpoint drops the
        record of the step that broke off after it was logged (a Ctrl-C in the logging or the checkpoint).
        TensorBoard keeps its points: a resume purges them (``purge_step``)."""
        self._jsonl.close()
        write_metrics(self.run_dir / METRICS_FILE, records)
        self._jsonl = open(self.run_dir / METRICS_FILE, "a")

    def log_image(self, tag: str, image, step: int) -> None:
        """An (H, W, 3) uint8 array or tensor, for figures."""
        if self._writer is not None:
            self._writer.add_image(tag, image, step, dataformats="HWC")
            self._writer.flush()

    def log_hparams(self, hparams: dict, metrics: dict) -> None:
        """Hyperparameters with final metrics, for TensorBoard's HParams dashboard."""
        if self._writer is None:
            return
        hp = {k: (v if isinstance(v, (int, float, str, bool)) else str(v)) for k, v in hparams.items()}
        mt = {
            f"final/{k}": float(v)
            for k, v in metrics.items()
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v))
        }
        self._writer.add_hparams(hp, mt, run_name=".")
        self._writer.flush()

    def close(self) -> None:
        self._jsonl.close()
        if self._writer is not None:
            self._writer.close()
