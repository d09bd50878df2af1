// The Models page: load an example or pasted text, draw it, check formulas, announce and apply actions.
"use strict";

const $ = (id) => document.getElementById(id);
const SHADE = "#b9e4b9";      // worlds where the checked formula holds
const state = { history: [], worlds: [], fills: {}, actions: {} };

function current() {
  return { model: $("model-text").value, format: $("format-select").value };
}

function setModel(text, format) {
  $("model-text").value = text;
  $("format-select").value = format;
}

async function draw() {
  $("model-error").textContent = "";
  clearCheck();
  try {
    const drawn = await api("/api/picture", current());
    state.worlds = drawn.worlds;
    $("picture-note").textContent = drawn.note || (drawn.explicit ? "" :
      "a knowledge structure, drawn as its explicit model");
    $("picture").innerHTML = drawn.svg || "";
    state.fills = {};
    drawn.worlds.forEach((_, k) => {
      const path = boxPath(k);
      if (path) state.fills[k] = path.style.fill;
    });
  } catch (error) {
    $("picture").innerHTML = "";
    $("model-error").textContent = error.message;
  }
}

function boxPath(k) {
  return document.querySelector(`#picture #box-${k} path`);
}

function shade(worlds) {
  state.worlds.forEach((name, k) => {
    const path = boxPath(k);
    if (!path) return;
    const holds = worlds !== null && worlds[name];
    path.style.fill = holds ? SHADE : state.fills[k];
    path.closest("g").dataset.holds = worlds === null ? "" : String(Boolean(holds));
  });
}

function clearCheck() {
  clearAnswer($("answer"));
  $("formula-error").textContent = "";
  $("where").textContent = "";
  $("explanation").textContent = "";
  shade(null);
}

function treeText(node, depth, lines) {
  const head = `${node.formula} is ${node.holds ? "true" : "false"} at ${node.world}`;
  lines.push("  ".repeat(depth) + head + (node.note ? `: ${node.note}` : ""));
  node.because.forEach((child) => treeText(child, depth + 1, lines));
  return lines;
}

async function check() {
  clearCheck();
  try {
    const answer = await api("/api/check", { ...current(), formula: $("formula-input").value });
    showAnswer($("answer"), answer.holds);
    if (answer.worlds) {
      const where = Object.keys(answer.worlds).filter((w) => answer.worlds[w]);
      $("where").textContent = `holds at ${where.length} of ${Object.keys(answer.worlds).length} worlds` +
        (where.length ? ": " + where.join(", ") : "") + " (shaded)";
      shade(answer.worlds);
      $("explanation").textContent = answer.explanations.map((t) => treeText(t, 0, []).join("\n")).join("\n\n");
    } else {
      $("where").textContent = `holds at ${answer.states} of ${answer.of} states` +
        (answer.state ? `; asked at the state {${answer.state.join(", ")}}` : "; asked on every state");
    }
  } catch (error) {
    $("formula-error").textContent = error.message;
  }
}

async function applyUpdate(request, label) {
  $("update-error").textContent = "";
  try {
    const before = current();
    const after = await api("/api/update", { ...before, ...request });
    state.history.push({ ...before, label });
    setModel(after.model, after.format);
    renderSteps();
    await draw();
  } catch (error) {
    $("update-error").textContent = error.message;
  }
}

function renderSteps() {
  $("steps").innerHTML = "";
  state.history.forEach((step) => {
    const item = document.createElement("li");
    item.textContent = step.label;
    $("steps").appendChild(item);
  });
  $("undo-button").disabled = state.history.length === 0;
}

async function undo() {
  const last = state.history.pop();
  if (!last) return;
  setModel(last.model, last.format);
  renderSteps();
  $("update-error").textContent = "";
  await draw();
}

async function loadExample(name) {
  const example = await api("/api/example?name=" + encodeURIComponent(name));
  setModel(example.text, example.format);
  state.history = [];
  renderSteps();
  await draw();
}

async function start() {
  const listing = await api("/api/examples");
  const groups = {};
  for (const example of listing.examples) {
    if (example.kind === "action") {
      const option = new Option(example.name, example.name);
      $("action-select").appendChild(option);
      continue;
    }
    const folder = example.name.split("/")[0];
    if (!groups[folder]) {
      groups[folder] = document.createElement("optgroup");
      groups[folder].label = folder;
      $("example-select").appendChild(groups[folder]);
    }
    groups[folder].appendChild(new Option(example.name, example.name));
  }
  $("example-select").addEventListener("change", (e) => loadExample(e.target.value));
  $("draw-button").addEventListener("click", draw);
  $("check-button").addEventListener("click", check);
  $("formula-input").addEventListener("keydown", (e) => { if (e.key === "Enter") check(); });
  $("announce-button").addEventListener("click", () => {
    const formula = $("announce-input").value;
    applyUpdate({ announce: formula }, `announce ${formula}`);
  });
  $("action-button").addEventListener("click", async () => {
    const name = $("action-select").value;
    try {
      const action = await api("/api/example?name=" + encodeURIComponent(name));
      await applyUpdate({ action: action.text, action_format: action.format }, `action ${name}`);
    } catch (error) {
      $("update-error").textContent = error.message;
    }
  });
  $("undo-button").addEventListener("click", undo);
  const first = new URLSearchParams(location.search).get("example") || "puzzles/muddy3.toml";
  $("example-select").value = first;
  await loadExample(first);
  document.body.dataset.ready = "true";
}

start();
