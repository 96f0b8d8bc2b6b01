// Reads an MCAP file with Foxglove's own libraries, as an independent check of
// fleet's writer: @mcap/core's stream reader (every CRC validated) and its
// indexed reader (footer, summary, chunk indexes), then decodes every message
// with the file's ros2msg schemas (@foxglove/rosmsg2-serialization).
// Run through scripts/mcap/check-foxglove (it installs the pinned packages).
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { decompress } from "fzstd";
import { readFileSync } from "fs";
const file = process.argv[2];
const bytes = readFileSync(file);
const decompressHandlers = { zstd: (buf, size) => decompress(buf, new Uint8Array(Number(size))) };
// 1. streaming reader, every CRC validated
const sr = new McapStreamReader({ validateCrcs: true, decompressHandlers });
sr.append(new Uint8Array(bytes));
let rec, counts = {};
while ((rec = sr.nextRecord())) counts[rec.type] = (counts[rec.type] ?? 0) + 1;
if (!sr.done()) throw new Error("stream reader not done");
console.log("stream reader:", JSON.stringify(counts));
// 2. indexed reader: footer -> summary -> chunk indexes -> messages, decoded with the schemas
const readable = { size: async () => BigInt(bytes.length), read: async (o, n) => new Uint8Array(bytes.subarray(Number(o), Number(o + n))) };
const ir = await McapIndexedReader.Initialize({ readable, decompressHandlers });
console.log("indexed reader: messages", ir.statistics.messageCount, "chunks", ir.chunkIndexes.length, "channels", ir.channelsById.size);
const readers = new Map();
for (const [id, ch] of ir.channelsById) {
  const schema = ir.schemasById.get(ch.schemaId);
  readers.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
}
let n = 0, first = {};
for await (const m of ir.readMessages()) {
  const ch = ir.channelsById.get(m.channelId);
  const v = readers.get(m.channelId).readMessage(m.data);
  n++;
  if (!(ch.topic in first)) first[ch.topic] = v;
}
console.log("decoded", n);
const p = first["/evo/pose"];
console.log("/evo/pose[0]", JSON.stringify(p.header), JSON.stringify(p.pose));
const imu = first["/imu"];
console.log("/imu[0]", JSON.stringify(imu.angular_velocity), JSON.stringify(imu.linear_acceleration), imu.orientation_covariance[0]);
const pc = first["/evo/points"];
console.log("/evo/points", pc.width, pc.fields.map(f => f.name).join(","), pc.data.length);
console.log("/tf", JSON.stringify(first["/tf"].transforms[0].child_frame_id));
