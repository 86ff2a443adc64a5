// Runs an ONNX model in onnxruntime (onnxruntime-node, installed by
// scripts/install-deps.sh into .deps/onnxruntime) on raw float32 inputs.
//   node onnxruntime_run.js MODULE_DIR MODEL SIZE INPUT.f32 OUTPUT.f32 [SIZE INPUT OUTPUT ...]
// Each input is 1 x 3 x SIZE x SIZE; prints each output's dims, one JSON line.
const fs = require('fs');
const path = require('path');

async function main() {
  const [moduleDir, model, ...runs] = process.argv.slice(2);
  const ort = require(path.join(moduleDir, 'node_modules', 'onnxruntime-node'));
  const session = await ort.InferenceSession.create(model, {intraOpNumThreads: 2, graphOptimizationLevel: 'disabled'});
  const shapes = [];
  for (let i = 0; i + 2 < runs.length; i += 3) {
    const size = parseInt(runs[i], 10);
    const bytes = fs.readFileSync(runs[i + 1]);
    const data = new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
    const feeds = {[session.inputNames[0]]: new ort.Tensor('float32', data, [1, 3, size, size])};
    const result = await session.run(feeds);
    const out = result[session.outputNames[0]];
    fs.writeFileSync(runs[i + 2], Buffer.from(out.data.buffer, out.data.byteOffset, out.data.byteLength));
    shapes.push(out.dims);
  }
  console.log(JSON.stringify(shapes));
}

main().catch((e) => {
  console.error(String(e && e.message ? e.message : e));
  process.exit(1);
});
