// A job's progress (GET /api/jobs/<id>/events): the bar counts the steps of the stage it is
// in (a render: extract, order, refine, render) and the line under it names that stage,
// after the stages already done: "extract ✓ · order ✓ · refine: 2 snapshot(s) (0 of 1)".

export function showProgress(bar, line, s) {
  bar.hidden = false;
  if (s.total) bar.value = s.done / s.total;
  else bar.removeAttribute("value");  // steps not known yet: an indeterminate bar
  bar.dataset.stage = s.stage || "";
  bar.title = s.stage ? `${s.stage}: ${s.done} of ${s.total}` : "";
  const before = (s.stages || []).slice(0, -1).map((t) => `${t.stage} \u2713`);
  const now = s.stage ? `${s.stage}: ${s.message}` : s.message;
  line.textContent = [...before, s.total ? `${now} (${s.done} of ${s.total})` : now].join(" \u00b7 ");
}
