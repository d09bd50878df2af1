// Calls to the JSON API: the parsed answer, or an Error carrying the API's message.
"use strict";

async function api(path, body) {
  const options = body === undefined ? {} :
    { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  const response = await fetch(path, options);
  const data = await response.json().catch(() => ({ error: `HTTP ${response.status}` }));
  if (!response.ok) throw new Error(data.error || `HTTP ${response.status}`);
  return data;
}

function showAnswer(element, holds) {
  element.textContent = holds ? "true" : "false";
  element.className = "answer " + (holds ? "true" : "false");
}

function clearAnswer(element) {
  element.textContent = "";
  element.className = "answer";
}
