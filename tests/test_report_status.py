"""The report's run-status section tells each kind of unfinished run what finishes it (README, "When things go
wrong": resume=true for an interrupted run, the corrected command without resume for a refused one), and keeps
its notes whole words."""

from lfd.report.runs import Completeness, RunStatus, status_section


def test_a_refused_run_is_told_to_rerun_corrected_without_resume():
    status = Completeness(runs=(RunStatus("0", "complete", "align=dba", ("A",), ("A",)),
                                RunStatus("1", "refused", "resample.delta=-1", note="resample.delta=-1: must be > 0")))
    text = status_section(status)
    assert "without `resume`" in text
    assert "resume=true" not in text  # nothing here is interrupted


def test_an_interrupted_run_is_told_to_resume_and_both_advices_appear_together():
    interrupted = Completeness(runs=(RunStatus("0", "incomplete", "align=dba", ("A", "B"), ("A",)),))
    assert "resume=true" in status_section(interrupted) and "without `resume`" not in status_section(interrupted)
    both = Completeness(runs=(*interrupted.runs, RunStatus("1", "refused", "x=1", note="bad")))
    assert "resume=true" in status_section(both) and "without `resume`" in status_section(both)


def test_a_long_note_is_cut_at_a_word_boundary():
    words = [f"word{i:03d}" for i in range(60)]  # 479 characters: more than the cell's 200
    status = Completeness(runs=(RunStatus("0", "refused", "x=1", note=" ".join(words)),))
    row = next(line for line in status_section(status).splitlines() if line.startswith("| 0 "))
    cell = row.rstrip(" |").rsplit("|", 1)[1].strip()
    assert cell.endswith(" ...") and len(cell) <= 200
    assert all(token in words for token in cell[: -len(" ...")].split())  # whole words only
