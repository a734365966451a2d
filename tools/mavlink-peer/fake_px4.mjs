// A fake PX4 for Swiftlet's link tests, on node-mavlink (an implementation independent of ours).
// It enforces PX4's offboard rules (PX4 docs, flight_modes/offboard.md): OFFBOARD is accepted only
// after more than 1 s of setpoints above 2 Hz; without setpoints for COM_OF_LOSS_T (1 s) it
// leaves OFFBOARD for its failsafe. It sends HEARTBEAT at 4 Hz (custom_mode: OFFBOARD or
// AUTO.LOITER, base_mode armed bit), HIGHRES_IMU at the interval SET_MESSAGE_INTERVAL asks for,
// COMMAND_ACKs, and answers TIMESYNC. node-mavlink checks every CRC.
//
//   node fake_px4.mjs --udp PORT | --fd N   [--seconds S] [--garbage]
//   --udp: to 127.0.0.1:PORT (our UDP link) from an ephemeral port; --fd: a pty master inherited
//   as file descriptor N. At the end, one JSON line of what it saw on stdout.
import { createRequire } from 'node:module';
import dgram from 'node:dgram';
import fs from 'node:fs';
import tty from 'node:tty';

const require = createRequire(import.meta.url);
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require('node-mavlink');
const REG = { ...minimal.REGISTRY, ...common.REGISTRY };

const arg = (name, dflt) => {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
};
const seconds = Number(arg('--seconds', '4'));
const garbage = process.argv.includes('--garbage');
const protocol = new MavLinkProtocolV2(1, 1);
const t0 = process.hrtime.bigint();
const now = () => Number(process.hrtime.bigint() - t0) / 1e9;  // s

let write;
let input;
if (arg('--udp')) {
  const sock = dgram.createSocket('udp4');
  const port = Number(arg('--udp'));
  write = (buf) => sock.send(buf, port, '127.0.0.1');
  input = sock;
  sock.bind(0);
} else {
  // A pty master: read through libuv's tty handle (epoll), not fs streams, whose blocking reads in
  // the thread pool would keep node from exiting.
  const fd = Number(arg('--fd'));
  const stream = new tty.ReadStream(fd);
  stream.setRawMode(true);
  write = (buf) => fs.writeSync(fd, buf);
  input = stream;
}

let seq = 0;
const send = (msg) => {
  let buf = protocol.serialize(msg, seq++ & 255);
  if (garbage) buf = Buffer.concat([buf, Buffer.from([0xfd, Math.random() * 256, 0x00, Math.random() * 256])]);
  write(buf);
};

const stats = { setpoints: 0, max_gap_ms: 0, first_setpoint_s: null, offboard_at_s: null, mode_denied: 0,
  armed: false, offboard_at_end: false, failsafe_at_s: null, type_mask_ok: true, last: null, heartbeats_seen: 0,
  timesync_answered: 0, crc_errors: 0 };
let streamSince = null, lastSp = null, imuPeriod = 0, offboard = false;

const splitter = new MavLinkPacketSplitter();
const parser = splitter.pipe(new MavLinkPacketParser());
if (input instanceof dgram.Socket) input.on('message', (m) => splitter.write(m));
else input.on('data', (d) => splitter.write(d));

parser.on('data', (packet) => {
  const clazz = REG[packet.header.msgid];
  if (!clazz) return;
  const m = packet.protocol.data(packet.payload, clazz);
  const t = now();
  switch (clazz.MSG_NAME) {
    case 'HEARTBEAT': stats.heartbeats_seen++; break;
    case 'SET_ATTITUDE_TARGET':
      if (m.typeMask !== 128) stats.type_mask_ok = false;
      if (lastSp === null || t - lastSp > 0.5) streamSince = t;
      if (lastSp !== null) stats.max_gap_ms = Math.max(stats.max_gap_ms, 1000 * (t - lastSp));
      if (stats.first_setpoint_s === null) stats.first_setpoint_s = t;
      lastSp = t;
      stats.setpoints++;
      stats.last = { roll_rate: m.bodyRollRate, pitch_rate: m.bodyPitchRate, yaw_rate: m.bodyYawRate, thrust: m.thrust };
      break;
    case 'COMMAND_LONG': {
      let result = 0;
      if (m.command === 400) stats.armed = m._param1 === 1 || m.param1 === 1;
      if (m.command === 511 && (m._param1 ?? m.param1) === 105) imuPeriod = (m._param2 ?? m.param2) / 1e6;
      if (m.command === 176 && (m._param2 ?? m.param2) === 6) {
        if (streamSince !== null && t - streamSince > 1.0 && t - lastSp < 0.5) {
          offboard = true;
          if (stats.offboard_at_s === null) stats.offboard_at_s = t;
        } else {
          result = 2;
          stats.mode_denied++;
        }
      }
      const ack = new common.CommandAck();
      ack.command = m.command;
      ack.result = result;
      send(ack);
      break;
    }
    case 'TIMESYNC':
      if (m.tc1 === 0n) {
        const r = new common.TimeSync();
        r.tc1 = BigInt(Math.round(t * 1e9)) + 5000000000n;
        r.ts1 = m.ts1;
        send(r);
        stats.timesync_answered++;
      }
      break;
  }
});

const hb = setInterval(() => {
  if (offboard && lastSp !== null && now() - lastSp > 1.0) {
    offboard = false;
    stats.failsafe_at_s = now();
  }
  const h = new minimal.Heartbeat();
  h.type = 2;
  h.autopilot = 12;
  h.baseMode = stats.armed ? 128 : 0;
  h.customMode = offboard ? (6 << 16) : ((4 << 16) | (3 << 24));
  h.systemStatus = 4;
  h.mavlinkVersion = 3;
  send(h);
}, 250);

let nextImu = 0;
const imuTimer = setInterval(() => {
  if (imuPeriod <= 0 || now() < nextImu) return;
  nextImu = now() + imuPeriod;
  const imu = new common.HighresImu();
  imu.timeUsec = BigInt(Math.round(now() * 1e6));
  imu.zacc = -9.81;
  send(imu);
}, 2);

setTimeout(() => {
  clearInterval(hb);
  clearInterval(imuTimer);
  stats.offboard_at_end = offboard;
  stats.crc_errors = splitter.invalidPackages;
  process.stdout.write(JSON.stringify(stats) + '\n');
  process.exit(0);
}, seconds * 1000);
