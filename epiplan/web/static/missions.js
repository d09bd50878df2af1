// The Mission page: run an example mission, then move through it with the slider and ask its robots.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG = "http://www.w3.org/2000/svg";
const run = { id: null, data: null, results: null };

function element(name, attributes, parent) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (parent) parent.appendChild(node);
  return node;
}

function frameAt(t) {  // the last frame at or before t
  const frames = run.data.frames;
  let low = 0, high = frames.length - 1;
  while (low < high) {
    const middle = Math.ceil((low + high) / 2);
    if (frames[middle].t <= t + 1e-9) low = middle; else high = middle - 1;
  }
  return low;
}

function drawMap() {
  if (!run.data) return;
  const t = Number($("time-slider").value);
  $("time-label").textContent = t.toFixed(1);
  $("ask-time").textContent = t.toFixed(1);
  const data = run.data, index = frameAt(t), frame = data.frames[index];
  const chosen = $("robot-select").selectedIndex;
  const map = $("map");
  map.innerHTML = "";
  map.setAttribute("viewBox", `0 0 ${data.width} ${data.height}`);
  const g = element("g", { transform: `translate(0 ${data.height}) scale(1 -1)` }, map);
  const unit = data.width / 100;
  element("rect", { x: 0, y: 0, width: data.width, height: data.height, fill: "#fcfcfc" }, g);
  for (const polygon of data.obstacles) {
    element("polygon", { points: polygon.map((p) => p.join(",")).join(" "), fill: "#555" }, g);
  }
  element("circle", { cx: data.base[0], cy: data.base[1], r: data.base_radius, fill: "none", stroke: "#777",
    "stroke-dasharray": `${unit} ${unit}`, "stroke-width": unit * 0.3 }, g);
  data.robots.forEach((robot, r) => {  // trails: the positions of the frames so far
    const points = data.frames.slice(0, index + 1).map((f) => f.positions[r].join(",")).join(" ");
    element("polyline", { points, fill: "none", stroke: robot.colour, "stroke-width": unit * 0.35,
      opacity: 0.6 }, g);
  });
  for (const [i, j] of frame.links) {
    const [a, b] = [frame.positions[i], frame.positions[j]];
    element("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], stroke: "#000", "stroke-width": unit * 0.3,
      "stroke-dasharray": `${unit} ${unit * 0.6}` }, g);
  }
  data.tasks.forEach((task, k) => {
    const colour = frame.completed[k] ? "green" : frame.discovered[k] ? "red" : "#999";
    element("circle", { cx: task[0], cy: task[1], r: data.task_radius, fill: "none", stroke: colour,
      "stroke-width": unit * 0.3 }, g);
    star(g, task, unit * 1.6, colour);
  });
  if (frame.particles && chosen >= 0) {
    frame.particles.forEach((particles, j) => {
      const robot = data.robots[j];
      particles.forEach((p, b) => {
        const ring = element("circle", { cx: p[0], cy: p[1], r: unit * 1.3, fill: "white", stroke: robot.colour,
          "stroke-width": unit * (j === chosen ? 0.6 : 0.35), opacity: 1 - 0.5 * b / particles.length,
          "data-particle": `${robot.name}-${b + 1}` }, g);
        if (j === chosen) ring.setAttribute("stroke-dasharray", `${unit * 0.8} ${unit * 0.4}`);
        label(map, data, p, String(b + 1), robot.colour, unit * 1.6);
      });
    });
  }
  if (frame.meeting) {
    const [x, y] = frame.meeting, d = unit * 1.2;
    element("path", { d: `M${x - d},${y - d}L${x + d},${y + d}M${x - d},${y + d}L${x + d},${y - d}`,
      stroke: "#000", "stroke-width": unit * 0.5 }, g);
  }
  data.robots.forEach((robot, r) => {
    const [x, y] = frame.positions[r], s = unit * (r === chosen ? 2.4 : 1.8);
    const shape = robot.aerial
      ? element("polygon", { points: `${x},${y + s} ${x - s},${y - s} ${x + s},${y - s}` }, g)
      : element("rect", { x: x - s * 0.8, y: y - s * 0.8, width: s * 1.6, height: s * 1.6 }, g);
    shape.setAttribute("fill", robot.colour);
    shape.setAttribute("stroke", "#000");
    shape.setAttribute("stroke-width", unit * (r === chosen ? 0.5 : 0.2));
    shape.setAttribute("data-robot", robot.name);
    const speed = frame.speed[r] !== undefined && frame.speed[r] < 1 ? ` ${Math.round(frame.speed[r] * 100)}%` : "";
    label(map, data, [x + s * 1.2, y + s * 1.2], robot.name + speed, "#000", unit * 2.2, "start");
  });
  $("beliefs").textContent = frame.beliefs.length ? frame.beliefs[chosen] || "" :
    "every robot connected: no particles";
  for (const item of $("event-list").children) {
    item.classList.toggle("current", Math.abs(Number(item.dataset.time) - t) < 1e-6);
  }
}

function star(parent, [x, y], size, colour) {
  const points = [];
  for (let k = 0; k < 10; k++) {
    const radius = k % 2 ? size * 0.45 : size, angle = Math.PI / 2 + k * Math.PI / 5;
    points.push(`${x + radius * Math.cos(angle)},${y + radius * Math.sin(angle)}`);
  }
  element("polygon", { points: points.join(" "), fill: colour }, parent);
}

function label(map, data, [x, y], text, colour, size, anchor = "middle") {  // text is not drawn upside down
  const node = element("text", { x, y: data.height - y, fill: colour, "font-size": size, "text-anchor": anchor,
    "dominant-baseline": "central", "font-family": "sans-serif" }, map);
  node.textContent = text;
}

function showRun(results, data) {
  run.results = results;
  run.data = data;
  const slider = $("time-slider");
  slider.max = results.mission_time_s;
  slider.step = results.dt_s;
  slider.value = 0;
  $("robot-select").innerHTML = "";
  data.robots.forEach((robot) => $("robot-select").appendChild(new Option(robot.name, robot.name)));
  $("event-list").innerHTML = "";
  for (const event of results.events) {
    const item = document.createElement("li");
    item.dataset.time = event.time_s;
    item.textContent = `${event.time_s.toFixed(1).padStart(6)}  ${event.action}  ${event.robots.join(",")}  ${event.text}`;
    item.addEventListener("click", () => { slider.value = event.time_s; drawMap(); });
    $("event-list").appendChild(item);
  }
  $("legend").innerHTML = "";
  data.robots.forEach((robot) => {
    const span = document.createElement("span");
    span.textContent = `${robot.aerial ? "▲" : "■"} ${robot.name} (${robot.type})`;
    span.style.color = robot.colour;
    $("legend").appendChild(span);
  });
  drawMap();
}

async function poll(id) {
  const status = await api(`/api/missions/${id}`);
  $("progress").value = status.progress;
  $("run-status").textContent = `mission ${status.mission}, ${status.method}, seed ${status.seed}: ${status.status}`;
  if (status.status === "done") {
    const data = await api(`/api/missions/${id}/frames`);
    const r = status.results;
    $("run-status").textContent = `mission ${status.mission}, ${status.method}, seed ${status.seed}: ` +
      `${r.completed ? "completed" : "not completed"} in ${r.mission_time_s} s simulated, ${r.events.length} events`;
    showRun(r, data);
    $("run-button").disabled = false;
    document.body.dataset.run = "done";
  } else if (status.status === "failed") {
    $("run-error").textContent = status.error;
    $("run-button").disabled = false;
  } else {
    setTimeout(() => poll(id), 250);
  }
}

async function start_run() {
  $("run-error").textContent = "";
  clearAnswer($("ask-answer"));
  document.body.dataset.run = "running";
  const seed = $("seed-input").value;
  try {
    $("run-button").disabled = true;
    const { id } = await api("/api/missions", { mission: $("mission-select").value,
      method: $("method-select").value, seed: seed === "" ? null : Number(seed) });
    run.id = id;
    await poll(id);
  } catch (error) {
    $("run-error").textContent = error.message;
    $("run-button").disabled = false;
  }
}

async function ask() {
  clearAnswer($("ask-answer"));
  $("ask-error").textContent = "";
  if (run.id === null || !run.data) {
    $("ask-error").textContent = "run a mission first";
    return;
  }
  const query = new URLSearchParams({ robot: $("robot-select").value, t: $("time-slider").value,
    formula: $("ask-input").value });
  try {
    const answer = await api(`/api/missions/${run.id}/ask?${query}`);
    showAnswer($("ask-answer"), answer.holds);
  } catch (error) {
    $("ask-error").textContent = error.message;
  }
}

async function start() {
  const listing = await api("/api/examples");
  listing.missions.forEach((name) => $("mission-select").appendChild(new Option(name, name)));
  listing.methods.forEach((name) => $("method-select").appendChild(new Option(name, name)));
  $("mission-select").value = "one_task";
  $("method-select").value = "proposed";
  $("run-button").addEventListener("click", start_run);
  $("time-slider").addEventListener("input", () => { clearAnswer($("ask-answer")); drawMap(); });
  $("robot-select").addEventListener("change", () => { clearAnswer($("ask-answer")); drawMap(); });
  $("ask-button").addEventListener("click", ask);
  $("ask-input").addEventListener("keydown", (e) => { if (e.key === "Enter") ask(); });
  document.body.dataset.ready = "true";
}

start();
