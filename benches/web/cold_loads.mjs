// Thirty phones open the Control page at the same moment: each fetches `/` and every bundle file it names, the
// way a browser asks (`Accept-Encoding: gzip, deflate, br`), over its own connection, on loopback. Rounds are
// bounded; the run stops by itself. Prints p50/p95 of a whole load and the server's CPU time per round.
//
//   node benches/web/cold_loads.mjs --server target/release/cablebot --site-root target/site [--clients 30 --rounds 5]
import * as http from "node:http";
import { parseArgs } from "node:util";
import { startServer } from "./server.mjs";

const { values: args } = parseArgs({
  options: {
    server: { type: "string", default: "target/release/cablebot" },
    "site-root": { type: "string", default: "target/site" },
    clients: { type: "string", default: "30" },
    rounds: { type: "string", default: "5" },
  },
});

function get(url, agent) {
  return new Promise((resolve, reject) => {
    const request = http.get(url, { agent, headers: { "accept-encoding": "gzip, deflate, br" } }, (response) => {
      const chunks = [];
      response.on("data", (chunk) => chunks.push(chunk));
      response.on("end", () => resolve({ status: response.statusCode, body: Buffer.concat(chunks) }));
    });
    request.setTimeout(60_000, () => request.destroy(new Error(`timeout on ${url}`)));
    request.on("error", reject);
  });
}

/** One phone's cold load: the page, then every bundle file it names (read once beforehand), all at once. */
async function coldLoad(base, files) {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 6 });
  const start = performance.now();
  let bytes = 0;
  const page = await get(base, agent);
  bytes += page.body.length;
  const assets = await Promise.all(files.map((file) => get(new URL(file, base), agent)));
  for (const asset of assets) {
    if (asset.status !== 200) throw new Error(`${asset.status} for a bundle file`);
    bytes += asset.body.length;
  }
  agent.destroy();
  return { ms: performance.now() - start, bytes };
}

const percentile = (values, p) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor((p / 100) * sorted.length))];
};

const server = await startServer(args.server, args["site-root"]);
try {
  const html = (await new Promise((resolve, reject) => {
    http.get(server.url, (r) => { let t = ""; r.on("data", (c) => (t += c)); r.on("end", () => resolve(t)); }).on("error", reject);
  }));
  const files = [...new Set([...html.matchAll(/(?:href|")(?:=")?(\/pkg\/[^"]+)"/g)].map((m) => m[1]))];
  const times = [];
  const cpu = [];
  let bytes = 0;
  for (let round = 0; round < Number(args.rounds); round++) {
    const cpuBefore = server.cpuSeconds();
    const loads = await Promise.all(Array.from({ length: Number(args.clients) }, () => coldLoad(server.url, files)));
    cpu.push(server.cpuSeconds() - cpuBefore);
    times.push(...loads.map((l) => l.ms));
    bytes = loads[0].bytes;
  }
  const result = {
    clients: Number(args.clients),
    rounds: Number(args.rounds),
    files,
    bytesPerLoad: bytes,
    p50Ms: percentile(times, 50),
    p95Ms: percentile(times, 95),
    serverCpuSecondsPerRound: cpu.reduce((a, b) => a + b, 0) / cpu.length,
  };
  console.log(JSON.stringify(result));
  console.log(`
| ${result.clients} simultaneous cold loads × ${result.rounds} rounds, loopback | figure |
|---|---|
| bytes per load (page + bundle, as sent) | ${(result.bytesPerLoad / 1000).toFixed(0)} KB |
| whole load, p50 / p95 | ${result.p50Ms.toFixed(0)} ms / ${result.p95Ms.toFixed(0)} ms |
| server CPU time per round of ${result.clients} loads | ${result.serverCpuSecondsPerRound.toFixed(2)} s |`);
} finally {
  server.stop();
}
