#include "pages.hpp"

namespace cgpip::dashboard {

namespace {

// Errors of the page's own scripts are shown in #errors (and counted in data-errors on <body>), so that a
// person sees them and a headless browser's DOM dump tells the tests.
#define CGPIP_PAGE_HEAD(TITLE)                                                                        \
  "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"                                 \
  "<meta name=\"viewport\" content=\"width=device-width\"><title>" TITLE                              \
  " - cgpip</title>"                                                                                  \
  "<link rel=\"stylesheet\" href=\"/static/style.css\">"                                              \
  "<script>window.cgpipErrors=[];function cgpipShowErrors(){var e=document.getElementById('errors');" \
  "if(e&&window.cgpipErrors.length){e.textContent=window.cgpipErrors.join('\\n');e.hidden=false;}"    \
  "if(document.body)document.body.dataset.errors=window.cgpipErrors.length;}"                         \
  "function cgpipError(m){window.cgpipErrors.push(String(m));cgpipShowErrors();}"                     \
  "window.addEventListener('error',function(e){cgpipError(e.message||'script error');});"             \
  "window.addEventListener('unhandledrejection',function(e){cgpipError(e.reason);});"                 \
  "document.addEventListener('DOMContentLoaded',cgpipShowErrors);</script>"                           \
  "<script src=\"/static/cgpip.js\" defer></script></head>\n"                                         \
  "<body data-errors=\"0\"><header><a href=\"/\">jobs</a> <a href=\"/islands\">islands</a>"           \
  " <a href=\"/metrics\">metrics</a> <span id=\"updated\"></span></header>"                           \
  "<pre id=\"errors\" hidden></pre>\n"

constexpr std::string_view kJobs = CGPIP_PAGE_HEAD("jobs") R"(<main data-page="jobs">
<h1>Jobs</h1>
<table id="jobs"><thead><tr><th>id</th><th>name</th><th>state</th><th>evaluations</th><th>per second</th>
<th>best fitness</th><th>training MCC</th><th>validation</th><th>islands</th><th>age</th></tr></thead>
<tbody></tbody></table>
<p id="empty" hidden>No jobs yet: <code>cgpip submit DATASET</code>.</p>
</main></body></html>
)";

constexpr std::string_view kJob = CGPIP_PAGE_HEAD("job") R"(<main data-page="job">
<h1 id="title">Job</h1>
<table id="scores"><tbody></tbody></table>
<p><button id="cancel" type="button">Cancel this job</button> <span id="cancel-result"></span></p>
<h2>Progress</h2>
<div class="curves"><img id="curve-evaluations" alt="best fitness and validation over evaluations">
<img id="curve-seconds" alt="best fitness and validation over time"></div>
<h2>The best detector on the validation images</h2>
<p class="legend"><span class="swatch found"></span>found <span class="swatch false-alarm"></span>false alarm
<span class="swatch missed"></span>missed</p>
<div id="overlays"><p class="note">Drawn when the job has a best.</p></div>
<h2>Downloads</h2>
<ul id="downloads"></ul>
<h2>Graph</h2>
<div id="graph"></div>
<h2>Generated C++</h2>
<pre id="code"></pre>
</main></body></html>
)";

constexpr std::string_view kIslands = CGPIP_PAGE_HEAD("islands") R"(<main data-page="islands">
<h1>Islands</h1>
<table id="islands"><thead><tr><th>island</th><th>host</th><th>process</th><th>job</th><th>evaluations</th>
<th>per second</th><th title="measured work per second, 1 = the machine of the cost table; jobs share islands by it">speed</th><th>last report</th></tr></thead><tbody></tbody></table>
<p id="none" hidden>No island has reported.</p>
</main></body></html>
)";

#undef CGPIP_PAGE_HEAD

constexpr std::string_view kStyle = R"(body{font-family:sans-serif;margin:0;color:#222}
header{background:#2c3e50;padding:8px 16px}header a{color:#fff;margin-right:16px;text-decoration:none}
header #updated{color:#bbb;font-size:12px;float:right}main{padding:8px 16px}
table{border-collapse:collapse;font-size:14px}td,th{padding:4px 10px;border-bottom:1px solid #ddd;text-align:right}
td:nth-child(2),th:nth-child(2),#scores td,#scores th{text-align:left}
.state-running{color:#1e8449;font-weight:bold}.state-failed{color:#c0392b}.state-cancelled{color:#888}
.curves img{width:640px;max-width:48%;border:1px solid #ddd;margin-right:8px}
#overlays figure{display:inline-block;margin:0 8px 8px 0}#overlays img{max-width:320px;border:1px solid #ddd}
.swatch{display:inline-block;width:12px;height:12px;margin:0 4px 0 12px;vertical-align:middle}
.found{background:rgb(60,200,60)}.false-alarm{background:rgb(230,40,40)}.missed{background:rgb(30,120,230)}
#graph img{max-width:100%}#code{background:#f6f6f6;padding:8px;max-height:480px;overflow:auto;font-size:12px}
#errors{background:#fdd;color:#900;padding:8px}
)";

constexpr std::string_view kScript = R"(// cgpip dashboard: polls /api and builds the page from text nodes only.
'use strict';
function el(tag, text, attrs) {
  const e = document.createElement(tag);
  if (text !== undefined && text !== null) e.textContent = String(text);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  return e;
}
function fixed(v, digits) { return v === null || v === undefined || Number.isNaN(v) ? '-' : Number(v).toFixed(digits); }
function age(seconds) {
  if (seconds === null || seconds === undefined) return '-';
  if (seconds < 120) return Math.round(seconds) + ' s';
  if (seconds < 7200) return Math.round(seconds / 60) + ' min';
  return (seconds / 3600).toFixed(1) + ' h';
}
async function getJson(url) {
  const r = await fetch(url, {cache: 'no-store'});
  if (!r.ok) throw new Error(url + ': HTTP ' + r.status);
  return r.json();
}
function updated() { document.getElementById('updated').textContent = 'updated ' + new Date().toLocaleTimeString(); }
function poll(fn) {
  const tick = () => fn().then(() => { updated(); document.body.dataset.ready = '1'; }, (e) => cgpipError(e.message));
  tick();
  setInterval(tick, 1000);
}

async function renderJobs() {
  const status = await getJson('/api/status');
  const body = document.querySelector('#jobs tbody');
  body.replaceChildren();
  for (const j of status.jobs) {
    const row = el('tr', null, {'data-job': j.id});
    const link = el('a', j.name, {href: '/job/' + j.id});
    const name = el('td'); name.append(link);
    row.append(el('td', j.id), name, el('td', j.state, {class: 'state-' + j.state}), el('td', j.evaluations),
      el('td', fixed(j.evaluations_per_second, 0)), el('td', fixed(j.best_fitness, 4)),
      el('td', fixed(j.training_score, 3)), el('td', fixed(j.validation_score, 3)),
      el('td', (j.islands || []).length), el('td', age(j.seconds)));
    body.append(row);
  }
  document.getElementById('empty').hidden = status.jobs.length > 0;
}

let shownBest = null;
async function renderJob() {
  const id = Number(location.pathname.split('/').pop());
  const j = await getJson('/api/jobs/' + id);
  document.title = 'job ' + id + ' ' + j.name + ' - cgpip';
  document.getElementById('title').textContent = 'Job ' + id + ': ' + j.name;
  const scores = document.querySelector('#scores tbody');
  scores.replaceChildren();
  for (const [k, v] of [['state', j.state], ['evaluations', j.evaluations],
                        ['evaluations per second', fixed(j.evaluations_per_second, 0)],
                        ['best fitness', fixed(j.best_fitness, 4)], ['training MCC', fixed(j.training_score, 3)],
                        ['validation', fixed(j.validation_score, 3)], ['islands', (j.islands || []).length],
                        ['rejected claims', j.rejected_claims], ['stop reason', j.stop_reason || '-']]) {
    const row = el('tr'); row.append(el('th', k), el('td', v)); scores.append(row);
  }
  document.getElementById('cancel').disabled = j.state !== 'running' && j.state !== 'queued';
  // The evaluations in the address make the browser fetch the curves again as the job goes on.
  document.getElementById('curve-evaluations').src = '/api/jobs/' + id + '/curve.svg?axis=evaluations&v=' + j.evaluations;
  document.getElementById('curve-seconds').src = '/api/jobs/' + id + '/curve.svg?axis=seconds&v=' + j.evaluations;
  if (j.best_evaluations === shownBest || j.best_evaluations === null) return;
  // A new best: its pictures, listing and downloads.
  const views = await getJson('/api/jobs/' + id + '/views');
  shownBest = j.best_evaluations;
  const overlays = document.getElementById('overlays');
  overlays.replaceChildren();
  for (const name of views.overlays) {
    const figure = el('figure');
    figure.append(el('img', null, {src: '/api/jobs/' + id + '/overlays/' + encodeURIComponent(name) + '?b=' + shownBest,
                                   alt: name}), el('figcaption', name));
    overlays.append(figure);
  }
  const graph = document.getElementById('graph');
  graph.replaceChildren();
  if (views.graph) graph.append(el('img', null, {src: '/api/jobs/' + id + '/graph.svg?b=' + shownBest, alt: 'graph'}));
  const code = await fetch('/api/jobs/' + id + '/code');
  document.getElementById('code').textContent = code.ok ? await code.text() : '(no export: ' + code.status + ')';
  const downloads = document.getElementById('downloads');
  downloads.replaceChildren();
  for (const file of views.downloads) {
    const item = el('li'); item.append(el('a', file, {href: '/api/jobs/' + id + '/files/' + encodeURIComponent(file),
                                                     download: file}));
    downloads.append(item);
  }
}
async function cancelJob() {
  const id = Number(location.pathname.split('/').pop());
  const token = window.prompt('The dashboard token (--http-token-file):');
  if (token === null) return;
  const r = await fetch('/api/jobs/' + id + '/cancel', {method: 'POST', headers: {Authorization: 'Bearer ' + token}});
  document.getElementById('cancel-result').textContent = r.ok ? 'cancelled' : 'refused: ' + (await r.text());
}

async function renderIslands() {
  const data = await getJson('/api/islands');
  const body = document.querySelector('#islands tbody');
  body.replaceChildren();
  for (const i of data.islands) {
    const row = el('tr', null, {'data-island': i.id});
    const job = el('td');
    if (i.job) job.append(el('a', i.job, {href: '/job/' + i.job})); else job.textContent = 'idle';
    row.append(el('td', i.id), el('td', i.host || '-'), el('td', i.process || '-'), job, el('td', i.evaluations),
               el('td', fixed(i.evaluations_per_second, 0)), el('td', i.speed > 0 ? fixed(i.speed, 2) : '-', {class: 'speed'}),
               el('td', age(i.seconds_since_report) + ' ago'));
    body.append(row);
  }
  document.getElementById('none').hidden = data.islands.length > 0;
}

document.addEventListener('DOMContentLoaded', () => {
  const page = document.querySelector('main').dataset.page;
  if (page === 'jobs') poll(renderJobs);
  if (page === 'job') {
    document.getElementById('cancel').addEventListener('click', () => cancelJob().catch((e) => cgpipError(e.message)));
    poll(renderJob);
  }
  if (page === 'islands') poll(renderIslands);
});
)";

}  // namespace

std::string_view jobs_page() { return kJobs; }
std::string_view job_page() { return kJob; }
std::string_view islands_page() { return kIslands; }
std::string_view style_sheet() { return kStyle; }
std::string_view page_script() { return kScript; }

}  // namespace cgpip::dashboard
