// Starts the release server on a free loopback port with a temporary configuration, for the web benchmarks.
import { spawn } from "node:child_process";
import * as fs from "node:fs";
import * as os from "node:os";
import * as path from "node:path";

export async function startServer(binary, siteRoot) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "cablebot-bench-"));
  const child = spawn(binary, ["--addr", "127.0.0.1:0", "--site-root", siteRoot, "--config", path.join(dir, "cablebot.toml")], {
    stdio: ["ignore", "pipe", "ignore"],
  });
  const url = await new Promise((resolve, reject) => {
    let seen = "";
    child.stdout.on("data", (chunk) => {
      seen += chunk;
      const match = seen.match(/cablebot listening on (http:\/\/\S+)/);
      if (match) resolve(`${match[1]}/`);
    });
    child.on("exit", (code) => reject(new Error(`the server exited (${code}) before listening`)));
    setTimeout(() => reject(new Error("the server did not start within 60 s")), 60_000).unref();
  });
  return {
    url,
    pid: child.pid,
    /** User + system CPU time the server has used so far, in seconds (Linux /proc). */
    cpuSeconds() {
      const fields = fs.readFileSync(`/proc/${child.pid}/stat`, "utf8").split(") ")[1].split(" ");
      // utime and stime, fields 14 and 15 of stat(5), in clock ticks (100 per second on Linux).
      return (Number(fields[11]) + Number(fields[12])) / 100;
    },
    stop() {
      child.kill("SIGTERM");
      fs.rmSync(dir, { recursive: true, force: true });
    },
  };
}
