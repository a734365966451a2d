#!/usr/bin/env node
// SPDX-License-Identifier: Apache-2.0
// Reads an MCAP file with the official @mcap/core library (an independent implementation of the
// spec) so tests can check our writer against it. Prints one JSON object:
//   {"messages": N, "channels": [topic...], "schemas": [name...], "per_channel": {topic: n}, ...}
// Default: McapIndexedReader (footer -> summary -> chunk indexes). --streaming: McapStreamReader
// fed the whole file; it stops at the first incomplete record (a truncated recording) and we
// report what it decoded up to there ("complete": false, "error" if it threw). Compressed chunks
// ("zstd", "lz4" frames) are decompressed with the WebAssembly builds of the reference libraries
// that Foxglove uses (@foxglove/wasm-zstd, @foxglove/wasm-lz4); "compression" lists the chunk
// compressions met ("" = none).
// Usage: node check.mjs FILE [--streaming]
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";

await Promise.all([zstd.isLoaded, lz4.isLoaded]);
// @mcap/core calls these with a chunk's records and its uncompressed_size.
const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => lz4(buffer, Number(size)),
};
const compressions = new Set();

function summarize(schemas, channels, perChannelId, messages) {
  const perChannel = {};
  for (const [id, n] of perChannelId) {
    const topic = channels.get(id)?.topic ?? `#${id}`;
    perChannel[topic] = (perChannel[topic] ?? 0) + n;
  }
  return {
    messages,
    channels: [...channels.values()].sort((a, b) => a.id - b.id).map((c) => c.topic),
    schemas: [...schemas.values()].sort((a, b) => a.id - b.id).map((s) => s.name),
    per_channel: perChannel,
    compression: [...compressions].sort(),
  };
}

async function readIndexed(path) {
  const handle = await open(path, "r");
  try {
    // The file-readable adapter the indexed reader needs: size() and positional read().
    const readable = {
      size: async () => BigInt((await handle.stat()).size),
      read: async (offset, size) => {
        const buffer = new Uint8Array(Number(size));
        const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
        if (bytesRead !== buffer.length) throw new Error(`short read at ${offset}`);
        return buffer;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    for (const chunk of reader.chunkIndexes) compressions.add(chunk.compression);
    const perChannelId = new Map();
    let messages = 0;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      messages += 1;
      perChannelId.set(message.channelId, (perChannelId.get(message.channelId) ?? 0) + 1);
    }
    const out = summarize(reader.schemasById, reader.channelsById, perChannelId, messages);
    out.mode = "indexed";
    out.complete = true;
    if (reader.statistics) {
      out.statistics_message_count = Number(reader.statistics.messageCount);
      out.chunk_count = reader.statistics.chunkCount;
    }
    return out;
  } finally {
    await handle.close();
  }
}

async function readStreaming(path) {
  const bytes = new Uint8Array(await readFile(path));
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers, includeChunks: true });
  const schemas = new Map();
  const channels = new Map();
  const perChannelId = new Map();
  let messages = 0;
  let error = null;
  try {
    reader.append(bytes);
    for (let record; (record = reader.nextRecord()); ) {
      if (record.type === "Chunk") compressions.add(record.compression);
      else if (record.type === "Schema") schemas.set(record.id, record);
      else if (record.type === "Channel") channels.set(record.id, record);
      else if (record.type === "Message") {
        messages += 1;
        perChannelId.set(record.channelId, (perChannelId.get(record.channelId) ?? 0) + 1);
      }
    }
  } catch (e) {
    error = String(e?.message ?? e);
  }
  const out = summarize(schemas, channels, perChannelId, messages);
  out.mode = "streaming";
  out.complete = reader.done();
  out.bytes_unparsed = reader.bytesRemaining();
  if (error !== null) out.error = error;
  return out;
}

const args = process.argv.slice(2);
const streaming = args.includes("--streaming");
const files = args.filter((a) => !a.startsWith("--"));
if (files.length !== 1) {
  console.error("usage: node check.mjs FILE [--streaming]");
  process.exit(2);
}
try {
  const out = streaming ? await readStreaming(files[0]) : await readIndexed(files[0]);
  console.log(JSON.stringify(out));
} catch (e) {
  console.log(JSON.stringify({ error: String(e?.message ?? e) }));
  process.exit(1);
}
