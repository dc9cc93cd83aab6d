// Reads an MCAP file of `conisim export` with readers that are not conisim's code (@mcap/core,
// @foxglove/rosmsg, @foxglove/rosmsg2-serialization, fzstd) and checks it against the facts
// tests/node/run_facts.py took from the run's HDF5 file.
//   node check_mcap.mjs FILE.mcap FACTS.json
// Exit 0 when every check passes; otherwise the failures on stderr and exit 1.
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { decompress } from "fzstd";

const [file, factsFile] = process.argv.slice(2);
const bytes = new Uint8Array(await readFile(file));
const facts = JSON.parse(await readFile(factsFile, "utf8"));
const failures = [];
const check = (ok, what) => {
  if (!ok) failures.push(what);
};
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

// 1. The whole file, record by record, with every CRC checked (chunks, data section, summary).
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const opcodes = new Map();
for (let r; (r = stream.nextRecord()); ) opcodes.set(r.type, (opcodes.get(r.type) ?? 0) + 1);
check(stream.done(), "the stream reader did not reach the trailing magic");
for (const t of ["Header", "Schema", "Channel", "Message", "DataEnd", "Statistics", "SummaryOffset", "Footer"])
  check((opcodes.get(t) ?? 0) > 0, `no ${t} record`);

// 2. The indexed view: summary, statistics, schemas, channels, chunk indexes.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
check(reader.header.profile === "ros2", `profile ${reader.header.profile}`);
const stats = reader.statistics;
check(stats !== undefined, "no statistics");
const readers = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  check(schema?.encoding === "ros2msg", `${ch.topic}: schema encoding ${schema?.encoding}`);
  check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding ${ch.messageEncoding}`);
  let defs;
  try {
    defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
  } catch (e) {
    failures.push(`${ch.topic}: schema ${schema.name} does not parse: ${e.message}`);
    continue;
  }
  readers.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(defs) });
}
const topics = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
for (const [topic, n] of Object.entries(facts.messages_per_topic)) {
  const id = [...topics].find(([, t]) => t === topic)?.[0];
  check(id !== undefined, `no channel ${topic}`);
  if (id !== undefined)
    check(Number(stats.channelMessageCounts.get(id)) === n,
          `${topic}: statistics count ${stats.channelMessageCounts.get(id)}, the run has ${n}`);
}
check(Number(stats.messageCount) === Object.values(facts.messages_per_topic).reduce((a, b) => a + b, 0),
      `statistics message count ${stats.messageCount}`);

// 3. Every message decodes with its schema, consuming its payload exactly; counts match; the
// samples the facts name round-trip.
const counts = new Map();
let lastLogTime = -1n;
const tfSamples = new Map(facts.tf_samples.map((s) => [BigInt(s.stamp_ns), s]));
const lidarFrames = new Map(facts.lidar_frames.map((f) => [BigInt(f.stamp_ns), f]));
let tfChecked = 0, lidarChecked = 0;
for await (const m of reader.readMessages()) {
  const r = readers.get(m.channelId);
  if (!r) continue;
  check(m.logTime >= lastLogTime, `messages out of log-time order at ${m.logTime}`);
  lastLogTime = m.logTime;
  counts.set(r.topic, (counts.get(r.topic) ?? 0) + 1);
  let msg;
  try {
    msg = r.reader.readMessage(m.data);
  } catch (e) {
    failures.push(`${r.topic} at ${m.logTime}: does not decode: ${e.message}`);
    continue;
  }
  check(!r.reader.lastReadHadTrailingBytes(), `${r.topic} at ${m.logTime}: trailing bytes after the message`);
  if (r.topic === "/tf" && tfSamples.has(m.logTime)) {
    const s = tfSamples.get(m.logTime);
    for (const want of s.transforms) {
      const t = msg.transforms.find((x) => x.header.frame_id === want.parent && x.child_frame_id === want.child);
      check(t !== undefined, `/tf at ${m.logTime}: no ${want.parent} -> ${want.child}`);
      if (!t) continue;
      const got = [t.transform.translation.x, t.transform.translation.y, t.transform.translation.z,
                   t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z];
      const err = Math.max(...got.map((g, k) => Math.abs(g - want.pose[k])));
      check(err <= 1e-9, `/tf at ${m.logTime}: ${want.parent} -> ${want.child} off by ${err}`);
      check(t.header.stamp.sec * 1e9 + t.header.stamp.nanosec === Number(m.logTime), "/tf stamp differs from log time");
    }
    tfChecked++;
  }
  if (r.topic === "/lidar/points" && lidarFrames.has(m.logTime)) {
    const f = lidarFrames.get(m.logTime);
    check(msg.header.frame_id === "ugv", `/lidar/points frame ${msg.header.frame_id}`);
    check(msg.width === f.points.length && msg.height === 1, `/lidar/points at ${m.logTime}: ${msg.width} points`);
    const view = new DataView(msg.data.buffer, msg.data.byteOffset, msg.data.byteLength);
    const off = Object.fromEntries(msg.fields.map((x) => [x.name, x.offset]));
    let bad = 0;
    for (let i = 0; i < Math.min(msg.width, f.points.length); i++)
      for (const [k, axis] of ["x", "y", "z"].entries())
        if (view.getFloat32(i * msg.point_step + off[axis], true) !== Math.fround(f.points[i][k])) bad++;
    check(bad === 0, `/lidar/points at ${m.logTime}: ${bad} coordinates differ from the run file`);
    lidarChecked++;
  }
}
for (const [topic, n] of Object.entries(facts.messages_per_topic))
  check((counts.get(topic) ?? 0) === n, `${topic}: read ${counts.get(topic) ?? 0} messages, the run has ${n}`);
check(tfChecked === facts.tf_samples.length, `checked ${tfChecked} of ${facts.tf_samples.length} /tf samples`);
check(lidarChecked === facts.lidar_frames.length, `checked ${lidarChecked} of ${facts.lidar_frames.length} frames`);

if (failures.length) {
  for (const f of failures.slice(0, 50)) console.error("FAIL " + f);
  console.error(`${failures.length} failures`);
  process.exit(1);
}
console.log(`ok: ${stats.messageCount} messages on ${reader.channelsById.size} channels, ` +
            `${tfChecked} transforms and ${lidarChecked} LiDAR frames compared, every CRC valid`);
