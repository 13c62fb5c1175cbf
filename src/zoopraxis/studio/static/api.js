// The studio's JSON API (src/zoopraxis/studio/app.py): every call answers JSON; a refusal
// is {"detail": "<one line>"} with its status, thrown as an ApiError.

export class ApiError extends Error {
  constructor(status, detail) {
    super(detail);
    this.status = status;
  }
}

async function call(method, path, body) {
  const options = { method, headers: {} };
  if (body !== undefined) {
    options.headers["Content-Type"] = "application/json";
    options.body = JSON.stringify(body);
  }
  const response = await fetch(path, options);
  let data = null;
  try {
    data = await response.json();
  } catch (e) {
    data = { detail: `${response.status} ${response.statusText}` };
  }
  if (!response.ok) throw new ApiError(response.status, data.detail || JSON.stringify(data));
  return data;
}

export const api = {
  project: () => call("GET", "/api/project"),
  addSnapshot: (body) => call("POST", "/api/snapshots", body),
  editSnapshot: (id, body) => call("PUT", `/api/snapshots/${encodeURIComponent(id)}`, body),
  deleteSnapshot: (id) => call("DELETE", `/api/snapshots/${encodeURIComponent(id)}`),
  marks: (body) => call("PUT", "/api/refine", body),
  outline: (id) => call("GET", `/api/outline/${encodeURIComponent(id)}`),
  editMotion: (id, body) => call("PUT", `/api/snapshots/${encodeURIComponent(id)}/motion`, body),
  settings: (body) => call("PUT", "/api/settings", body),
  order: () => call("POST", "/api/order"),
  orderEnergy: (body) => call("POST", "/api/order/energy", body),
  saveOrder: (body) => call("PUT", "/api/order", body),
  propose: () => call("POST", "/api/propose"),
  extract: () => call("POST", "/api/extract"),
  render: (body) => call("POST", "/api/render", body),
  job: (id) => call("GET", `/api/jobs/${encodeURIComponent(id)}`),
  undo: () => call("POST", "/api/undo"),
  redo: () => call("POST", "/api/redo"),
};

// Follow a job's progress by Server-Sent Events; resolves with its last state.
export function follow(job, onProgress) {
  return new Promise((resolve) => {
    const source = new EventSource(`/api/jobs/${encodeURIComponent(job)}/events`);
    source.onmessage = (event) => {
      const state = JSON.parse(event.data);
      onProgress(state);
      if (state.state === "done" || state.state === "failed") {
        source.close();
        resolve(state);
      }
    };
    source.onerror = async () => {  // the stream broke: ask once, the job itself goes on
      source.close();
      resolve(await api.job(job));
    };
  });
}
