// An independent MAVLink 2 peer for Swiftlet's interop tests: node-mavlink (pinned in
// package.json) encodes and decodes frames, so our codec is checked against code we did not write.
//
//   node peer.mjs decode [PASSPHRASE]  stdin: hex text (frames, garbage allowed; whitespace ignored)
//                                      stdout: one JSON object per packet, then {"stats": ...}
//   node peer.mjs encode               stdin: one JSON spec per line:
//                                        {"msgid", "seq", "sysid", "compid", "fields": {name: value},
//                                         "sign": {"passphrase", "link_id", "unix_ms"}}  (sign optional)
//                                      stdout: one hex frame per line
// Field names are the XML's (snake_case); 64-bit integers travel as decimal strings.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';

const require = createRequire(import.meta.url);
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, MavLinkPacketSignature, minimal, common } =
  require('node-mavlink');
const REG = { ...minimal.REGISTRY, ...common.REGISTRY };

const is64 = (f) => f.type.startsWith('uint64_t') || f.type.startsWith('int64_t');
const plain = (v) => (typeof v === 'bigint' ? v.toString() : Array.isArray(v) ? v.map(plain) : v);

function toJson(data, clazz) {
  const out = {};
  for (const f of clazz.FIELDS) out[f.source] = plain(data[f.name]);
  return out;
}

function fromJson(fields, clazz) {
  const m = new clazz();
  for (const f of clazz.FIELDS) {
    if (!(f.source in fields)) continue;
    const v = fields[f.source];
    m[f.name] = is64(f) ? (Array.isArray(v) ? v.map(BigInt) : BigInt(v)) : v;
  }
  return m;
}

const input = readFileSync(0, 'utf8');
const mode = process.argv[2];

if (mode === 'encode') {
  for (const line of input.split('\n')) {
    if (!line.trim()) continue;
    const spec = JSON.parse(line);
    const clazz = REG[spec.msgid];
    const flags = spec.sign ? MavLinkProtocolV2.IFLAG_SIGNED : 0;
    const protocol = new MavLinkProtocolV2(spec.sysid, spec.compid, flags);
    let buf = protocol.serialize(fromJson(spec.fields, clazz), spec.seq);
    if (spec.sign) {
      buf = protocol.sign(buf, spec.sign.link_id, MavLinkPacketSignature.key(spec.sign.passphrase), spec.sign.unix_ms);
    }
    process.stdout.write(buf.toString('hex') + '\n');
  }
} else if (mode === 'decode') {
  const key = process.argv[3] !== undefined ? MavLinkPacketSignature.key(process.argv[3]) : null;
  const splitter = new MavLinkPacketSplitter();
  const parser = splitter.pipe(new MavLinkPacketParser());
  parser.on('data', (packet) => {
    const clazz = REG[packet.header.msgid];
    const out = {
      msgid: packet.header.msgid,
      seq: packet.header.seq,
      sysid: packet.header.sysid,
      compid: packet.header.compid,
      len: packet.header.payloadLength,
      signed: packet.signature !== null,
    };
    if (packet.signature) {
      out.link_id = packet.signature.linkId;
      out.timestamp = packet.signature.timestamp;
      out.signature_ok = key !== null ? packet.signature.matches(key) : null;
    }
    if (clazz) out.fields = toJson(packet.protocol.data(packet.payload, clazz), clazz);
    process.stdout.write(JSON.stringify(out) + '\n');
  });
  parser.on('end', () => {
    const stats = { valid: splitter.validPackages, invalid: splitter.invalidPackages, unknown: splitter.unknownPackagesCount };
    process.stdout.write(JSON.stringify({ stats }) + '\n');
  });
  splitter.end(Buffer.from(input.replace(/\s+/g, ''), 'hex'));
} else {
  process.stderr.write('usage: node peer.mjs encode|decode [PASSPHRASE]\n');
  process.exit(2);
}
