// Cross-check of flatflight's MAVLink framing and messages against node-mavlink, an
// independent implementation generated from the same XML definitions.
// Usage: node check_peer.mjs PATH/TO/mavlink_peer_tool   (exit 0: all checks passed)
import { execFileSync } from 'node:child_process';
import { Readable } from 'node:stream';
import {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2,
  MavLinkPacketSignature, minimal, common,
} from 'node-mavlink';

const tool = process.argv[2];
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
let failures = 0;
function check(name, ok, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} - ${name}${ok ? '' : ' ' + detail}`);
  if (!ok) failures++;
}
const show = (m) => JSON.stringify(m, (k, v) => (typeof v === 'bigint' ? v.toString() : v));
const near = (a, b) => Math.abs(Number(a) - Number(b)) <= 1e-6 * Math.max(1, Math.abs(Number(b)));

async function parseWithNode(buffer) {
  const packets = [];
  const reader = Readable.from([buffer]).pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser());
  for await (const packet of reader) {
    const clazz = REGISTRY[packet.header.msgid];
    packets.push({ header: packet.header, data: packet.protocol.data(packet.payload, clazz) });
  }
  return packets;
}

// 1. flatflight writes, node-mavlink reads.
const emitted = execFileSync(tool, ['emit']);
const packets = await parseWithNode(emitted);
check('node-mavlink reads all 12 frames flatflight wrote', packets.length === 12, `got ${packets.length}`);
const [hb, st, lp, od, ts, mo, cl, aq, at, ak, ev, vp] = packets.map((p) => p.data);
check('sequence numbers count from 200, sender ids',
  packets.every((p, i) => p.header.seq === 200 + i && p.header.sysid === 7 && p.header.compid === 42));
check('HEARTBEAT fields', hb.type === 13 && hb.autopilot === 12 && hb.baseMode === 129 &&
  hb.customMode === 393216 && hb.systemStatus === 4 && hb.mavlinkVersion === 3);
check('SET_ATTITUDE_TARGET fields and thrust_body extension',
  st.timeBootMs === 123456 && near(st.q[0], 0.5) && near(st.q[2], -0.5) && near(st.thrust, 0.625) &&
  st.typeMask === 3 && near(st.thrustBody[2], -0.625) && near(st.bodyYawRate, 0.75),
  JSON.stringify(st));
check('LOCAL_POSITION_NED fields', lp.timeBootMs === 99 && near(lp.x, 1.5) && near(lp.y, -2.25) &&
  near(lp.z, -3) && near(lp.vz, 0.5));
check('ODOMETRY fields', BigInt(od.timeUsec) === 1234567890123n && near(od.x, 4) &&
  near(od.vy, -1.5) && near(od.yawspeed, 0.25) && od.quality === 77 && Number.isNaN(od.poseCovariance[0]));
check('TIMESYNC fields', BigInt(ts.ts1) === 987654321012n && BigInt(ts.tc1) === 0n && ts.targetSystem === 1);
check('ATT_POS_MOCAP fields', BigInt(mo.timeUsec) === 55n && near(mo.q[3], 1) && near(mo.x, 0.125) &&
  near(mo.z, -1));
check('COMMAND_LONG fields', cl.command === 400 && near(cl._param1, 1) && near(cl._param2, 21196) &&
  cl.targetSystem === 1);
check('ATTITUDE_QUATERNION fields', aq.timeBootMs === 4242 && near(aq.q1, 0) && near(aq.q2, 1) &&
  near(aq.rollspeed, -0.5) && near(aq.yawspeed, 2), JSON.stringify(aq));
check('ATTITUDE_TARGET fields', at.timeBootMs === 777 && near(at.q[1], -0.5) && near(at.q[3], 0.5) &&
  near(at.bodyPitchRate, 0.125) && near(at.thrust, 0.375) && at.typeMask === 128, JSON.stringify(at));
check("COMMAND_ACK fields", ak.command === 176 && ak.result === 1 && ak.targetSystem === 245 &&
  ak.targetComponent === 191, JSON.stringify(ak));
// Motion capture for PX4's EKF2: frame LOCAL_NED (1), child BODY_FRD (12), estimator VISION (2),
// the pose covariance's diagonal at 0, 6, 11 (position) and 15, 18, 20 (attitude).
check('ODOMETRY for external vision', BigInt(ev.timeUsec) === 31415926n && near(ev.x, 1.25) &&
  near(ev.z, -2) && ev.frameId === 1 && ev.childFrameId === 12 && ev.estimatorType === 2 &&
  ev.quality === 100 && ev.resetCounter === 3 && Number.isNaN(ev.vx) &&
  near(ev.poseCovariance[0], 4e-6) && near(ev.poseCovariance[6], 4e-6) &&
  near(ev.poseCovariance[11], 4e-6) && near(ev.poseCovariance[15], 1e-4) &&
  near(ev.poseCovariance[20], 1e-4) && ev.poseCovariance[1] === 0 &&
  Number.isNaN(ev.velocityCovariance[0]) && near(ev.q[0], Math.cos(0.25)) &&
  near(ev.q[3], Math.sin(0.25)), show(ev));
check('VISION_POSITION_ESTIMATE for ArduPilot', BigInt(vp.usec) === 31415926n && near(vp.x, 1.25) &&
  near(vp.y, -0.5) && near(vp.yaw, 0.5) && near(vp.roll, 0) && near(vp.covariance[0], 4e-6) &&
  near(vp.covariance[15], 1e-4) && vp.resetCounter === 3, show(vp));

// 2. node-mavlink writes (MAVLink 1 and 2, signed, extensions, garbage between), flatflight reads.
const v2 = new MavLinkProtocolV2(9, 1);
const v1 = new MavLinkProtocolV1(9, 1);
const heartbeat = new minimal.Heartbeat();
heartbeat.type = 2; heartbeat.autopilot = 3; heartbeat.baseMode = 1; heartbeat.customMode = 4;
heartbeat.systemStatus = 3; heartbeat.mavlinkVersion = 3;
const target = new common.SetAttitudeTarget();
target.timeBootMs = 5; target.q = [0.25, 0.75, 0, 0]; target.thrust = 0.5; target.typeMask = 7;
target.thrustBody = [0, 0, -0.5]; target.bodyYawRate = -0.125; target.targetSystem = 1; target.targetComponent = 1;
const pos = new common.LocalPositionNed();
pos.timeBootMs = 1; pos.x = 3.5; pos.y = -1; pos.z = -2; pos.vz = 0.25;
const odo = new common.Odometry();
odo.timeUsec = 42n; odo.x = -7; odo.vy = 2.5; odo.q = [1, 0, 0, 0]; odo.quality = -1;
odo.poseCovariance = new Array(21).fill(0); odo.velocityCovariance = new Array(21).fill(0);
const ack = new common.CommandAck();
ack.command = 176; ack.result = 0;
const key = MavLinkPacketSignature.key('flatflight');
// The signing protocol sets incompat flag 0x01 (signed) in the header it serialises.
const v2signed = new MavLinkProtocolV2(9, 1, MavLinkProtocolV2.IFLAG_SIGNED);
const signed = v2signed.sign(v2signed.serialize(heartbeat, 11), 1, key, 1700000000000);
const garbage = Buffer.from([0x00, 0xfd, 0x13, 0xfe, 0x55, 0xaa]);
const stream = Buffer.concat([
  garbage, v1.serialize(heartbeat, 10), garbage, signed, v2.serialize(target, 12), garbage,
  v2.serialize(pos, 13), v2.serialize(odo, 14), garbage, v2.serialize(ack, 15),
]);
const lines = execFileSync(tool, ['parse'], { input: stream }).toString().trim().split('\n');
check('flatflight reads all 6 frames node-mavlink wrote', lines.length === 6, lines.join(' | '));
const has = (i, ...parts) => lines[i] !== undefined && parts.every((p) => lines[i].split(' ').includes(p));
check('MAVLink 1 HEARTBEAT', has(0, 'HEARTBEAT', 'v1', 'seq=10', 'sys=9', 'type=2', 'autopilot=3', 'custom_mode=4'), lines[0]);
check('signed MAVLink 2 HEARTBEAT', has(1, 'HEARTBEAT', 'v2', 'seq=11', 'signed=1', 'type=2'), lines[1]);
check('SET_ATTITUDE_TARGET with thrust_body', has(2, 'SET_ATTITUDE_TARGET', 'q0=0.25', 'q1=0.75', 'thrust=0.5',
  'type_mask=7', 'thrust_body2=-0.5', 'yaw_rate=-0.125'), lines[2]);
check('LOCAL_POSITION_NED', has(3, 'LOCAL_POSITION_NED', 'x=3.5', 'y=-1', 'z=-2', 'vz=0.25'), lines[3]);
check('ODOMETRY', has(4, 'ODOMETRY', 'time_usec=42', 'x=-7', 'vy=2.5', 'quality=-1'), lines[4]);
check('COMMAND_ACK', has(5, 'COMMAND_ACK', 'command=176', 'result=0'), lines[5]);

console.log(failures === 0 ? 'all peer checks passed' : `${failures} peer checks failed`);
process.exit(failures === 0 ? 0 : 1);
