// Show the selected plan: copy its rows of each per-plan table into the shown source,
// move the makespan line and write the plan's summary. Bokeh runs this with the args
// plans, pairs ([all, shown] sources), span and summary.
const chosen = plans.selected.indices
if (chosen.length > 0) {
  const k = chosen[0]
  for (const [all, shown] of pairs) {
    const plan = all.data.plan
    const keep = []
    for (let r = 0; r < plan.length; r++) {
      if (plan[r] === k) keep.push(r)
    }
    const data = {}
    for (const name of Object.keys(all.data)) {
      const column = all.data[name]
      data[name] = keep.map((r) => column[r])
    }
    shown.data = data
  }
  span.location = plans.data.makespan_h[k]
  summary.text = plans.data.summary[k]
}
