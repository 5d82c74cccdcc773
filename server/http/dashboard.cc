// The dashboard page served at "/": polls /v1/jobs (every ?interval_ms= milliseconds, 1000 by
// default) and redraws the job table with a progress bar per job. Each row carries its data as
// attributes (data-job, data-state, data-fraction and data-first-fraction: the fraction when the
// page first saw the job), and <body data-polls> counts the completed polls, so scripts and
// tests can read what the page shows.
#include "server/http/ops_server.h"

namespace graindem::server::http {

const char* DashboardHtml() {
  return R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>graindemd jobs</title>
<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; width: 100%; }
th, td { text-align: left; padding: 0.3em 0.6em; border-bottom: 1px solid #ddd; }
.bar { width: 12em; height: 0.9em; background: #eee; border-radius: 3px; overflow: hidden; }
.fill { height: 100%; background: #3a7; }
.FAILED .fill { background: #c33; } .CANCELLED .fill { background: #999; }
#status { color: #666; font-size: 0.9em; }
</style>
</head>
<body data-polls="0">
<h1>graindemd jobs</h1>
<p id="status">loading…</p>
<table>
<thead><tr><th>job</th><th>name</th><th>kind</th><th>state</th><th>progress</th>
<th>step</th><th>throughput [steps/s]</th><th>time left [s]</th></tr></thead>
<tbody id="jobs"></tbody>
</table>
<script>
"use strict";
const params = new URLSearchParams(location.search);
const intervalMs = Math.max(100, Number(params.get("interval_ms")) || 1000);
const firstFraction = new Map();
let polls = 0;

function cell(row, text) {
  const td = document.createElement("td");
  td.textContent = text;
  row.appendChild(td);
  return td;
}

function render(feed) {
  const body = document.getElementById("jobs");
  body.replaceChildren();
  for (const job of feed.jobs || []) {
    const p = job.progress || {};
    const fraction = Math.min(1, Math.max(0, Number(p.fraction) || 0));
    if (!firstFraction.has(job.name)) firstFraction.set(job.name, fraction);
    const row = document.createElement("tr");
    row.className = job.state;
    row.dataset.job = job.name;
    row.dataset.state = job.state;
    row.dataset.fraction = String(fraction);
    row.dataset.firstFraction = String(firstFraction.get(job.name));
    cell(row, job.name);
    cell(row, job.displayName || "");
    cell(row, (job.kind || "").replace("JOB_KIND_", "").toLowerCase());
    cell(row, job.state + (p.stage ? " (" + p.stage + ")" : ""));
    const bar = document.createElement("div");
    bar.className = "bar";
    bar.setAttribute("role", "progressbar");
    bar.setAttribute("aria-valuenow", (100 * fraction).toFixed(1));
    const fill = document.createElement("div");
    fill.className = "fill";
    fill.style.width = (100 * fraction).toFixed(1) + "%";
    bar.appendChild(fill);
    const td = cell(row, "");
    td.appendChild(bar);
    td.appendChild(document.createTextNode(" " + (100 * fraction).toFixed(1) + " %"));
    cell(row, (p.step || "0") + " / " + (p.totalSteps || "0"));
    cell(row, job.state === "RUNNING" ? Number(p.stepsPerSecond || 0).toFixed(0) : "");
    cell(row, job.state === "RUNNING" && p.etaS ? Number(p.etaS).toFixed(1) : "");
    body.appendChild(row);
  }
}

async function poll() {
  try {
    // A server with a token: the page was opened as /?token=..., and the feed gets it too.
    const token = new URLSearchParams(window.location.search).get("token");
    const headers = token ? {Authorization: "Bearer " + token} : {};
    const response = await fetch("/v1/jobs", {cache: "no-store", headers});
    if (!response.ok) throw new Error("HTTP " + response.status);
    render(await response.json());
    polls += 1;
    document.body.dataset.polls = String(polls);
    document.getElementById("status").textContent =
        "updated " + new Date().toLocaleTimeString() + ", every " + intervalMs + " ms";
  } catch (e) {
    document.getElementById("status").textContent = "cannot reach the server: " + e.message;
  }
  setTimeout(poll, intervalMs);
}
poll();
</script>
</body>
</html>
)html";
}

}  // namespace graindem::server::http
