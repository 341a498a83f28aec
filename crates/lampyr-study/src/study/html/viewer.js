/* The report's 3D view: the scene mesh, coloured by its vertex colours, in a WebGL canvas.
 *
 * The page carries the mesh as a binary glTF 2.0 file (GLB), base64, in
 * <script id="model" type="application/octet-stream">, and the canvas <canvas id="view3d"> in
 * <figure id="view">. The mesh is one primitive of triangles with POSITION and COLOR_0 (linear
 * RGB, shown in sRGB); other attributes, such as _ILLUMINANCE_LX, are ignored. Scenes are z-up,
 * in metres. Drag to turn the view about the centre of the bounding box, turn the wheel to come
 * closer or go further, double-click to return to the first view. The view is drawn after each
 * change only, and window.lampyrView = {azimuth, elevation (degrees), distance (m), frames}
 * follows it. Where there is no model, the model cannot be read or there is no WebGL, a
 * <p class="view-message"> in the figure says so; nothing is thrown and nothing is logged.
 */
(function () {
  'use strict';

  const BACKGROUND = [0.97, 0.97, 0.96];         // clear colour, sRGB
  const UNCOLOURED = [0.6, 0.6, 0.6];            // linear RGB where a mesh has no COLOR_0
  const FIELD_OF_VIEW = 40 * Math.PI / 180;      // vertical, radians
  const FIRST_VIEW = { azimuth: -50, elevation: 30 };  // degrees: from the front right, above
  const DEGREES_PER_PIXEL = 0.4;                 // turn per pixel dragged
  const WHEEL_SCALE = 0.002;                     // distance factor e^(0.002 per wheel pixel)
  const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
  const COMPONENT_BYTES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };

  /* One shader pair in GLSL ES 1.00, which WebGL 1 and WebGL 2 both take. The headlight term
   * 0.75 + 0.25 |n·v| only darkens a face by up to a quarter, so that its colour still reads as a
   * value of the legend; |n·v| because rooms are seen from inside and outside alike. */
  const VERTEX_SHADER = `
    attribute vec3 position;
    attribute vec3 colour;
    attribute vec3 normal;
    uniform mat4 viewProjection;
    uniform vec3 eye;
    varying vec3 linearColour;
    varying float shade;
    void main() {
      linearColour = colour;
      shade = 0.75 + 0.25 * abs(dot(normal, normalize(eye - position)));
      gl_Position = viewProjection * vec4(position, 1.0);
    }`;
  const FRAGMENT_SHADER = `
    precision mediump float;
    varying vec3 linearColour;
    varying float shade;
    vec3 toSrgb(vec3 c) {  // IEC 61966-2-1 transfer function
      c = clamp(c, 0.0, 1.0);
      return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
    }
    void main() {
      gl_FragColor = vec4(toSrgb(linearColour) * shade, 1.0);
    }`;

  // Reading the model ---------------------------------------------------------------------------

  function decodeBase64(text) {
    let binary;
    try {
      binary = atob(text.replace(/\s+/g, ''));
    } catch (error) {
      throw new Error('the model is not valid base64');
    }
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  /* Splits a GLB file into its JSON and its binary chunk (glTF 2.0 specification, section 4.4). */
  function readGlb(bytes) {
    const data = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (bytes.byteLength < 20 || data.getUint32(0, true) !== 0x46546C67) fail('the model is not a GLB file');
    const version = data.getUint32(4, true);
    if (version !== 2) fail('the model is glTF version ' + version + ', not 2');
    const length = data.getUint32(8, true);
    if (length > bytes.byteLength) fail('the GLB header says ' + length + ' bytes, the model has ' + bytes.byteLength);
    let json = null;
    let bin = null;
    for (let offset = 12; offset + 8 <= length;) {
      const chunkLength = data.getUint32(offset, true);
      const chunkType = data.getUint32(offset + 4, true);
      const start = offset + 8;
      if (start + chunkLength > length) fail('GLB chunk at byte ' + offset + ' runs past the end of the file');
      if (chunkType === 0x4E4F534A && json === null) {
        json = JSON.parse(new TextDecoder('utf-8').decode(bytes.subarray(start, start + chunkLength)));
      } else if (chunkType === 0x004E4942 && bin === null) {
        bin = bytes.subarray(start, start + chunkLength);
      }
      offset = start + chunkLength;  // chunk lengths are multiples of 4, so the next is aligned
    }
    if (json === null) fail('the GLB file has no JSON chunk');
    return { json, bin };
  }

  /* The values of an accessor as a flat array (Float32Array, or Uint32Array for integers), with
   * its byteOffset, its buffer view's byteOffset and byteStride, each read checked against the
   * bounds of the view and of the binary chunk. */
  function readAccessor(gltf, bin, index, name) {
    const accessor = (gltf.accessors || [])[index];
    if (!accessor) fail(name + ' names accessor ' + index + ', which is missing');
    if (accessor.sparse) fail(name + ' is a sparse accessor, which this view does not read');
    const components = COMPONENTS[accessor.type];
    const size = COMPONENT_BYTES[accessor.componentType];
    const count = accessor.count;
    if (!components || !size) fail(name + ' has type ' + accessor.type + ' of component ' + accessor.componentType);
    if (!Number.isInteger(count) || count < 0) fail(name + ' has count ' + count);
    const view = (gltf.bufferViews || [])[accessor.bufferView];
    if (!view) fail(name + ' has no buffer view');
    if ((view.buffer || 0) !== 0 || bin === null) fail(name + ' lies outside the GLB binary chunk');
    const viewStart = view.byteOffset || 0;
    const viewEnd = viewStart + view.byteLength;
    const stride = view.byteStride || components * size;
    const start = viewStart + (accessor.byteOffset || 0);
    const end = count > 0 ? start + stride * (count - 1) + components * size : start;
    if (!(viewEnd <= bin.byteLength) || end > viewEnd) fail(name + ' runs past the end of its buffer view');
    const data = new DataView(bin.buffer, bin.byteOffset, bin.byteLength);
    const integer = accessor.componentType !== 5126 && !accessor.normalized;
    const values = integer ? new Uint32Array(count * components) : new Float32Array(count * components);
    const read = {
      5120: (at) => data.getInt8(at), 5121: (at) => data.getUint8(at),
      5122: (at) => data.getInt16(at, true), 5123: (at) => data.getUint16(at, true),
      5125: (at) => data.getUint32(at, true), 5126: (at) => data.getFloat32(at, true),
    }[accessor.componentType];
    // Normalised integers map to [0, 1] or [-1, 1] (glTF 2.0, section 3.11).
    const largest = { 5120: 127, 5121: 255, 5122: 32767, 5123: 65535, 5125: 4294967295 };
    const scale = accessor.normalized ? largest[accessor.componentType] || 1 : 1;
    for (let i = 0; i < count; i++) {
      for (let k = 0; k < components; k++) {
        const value = read(start + i * stride + k * size);
        values[i * components + k] = scale === 1 ? value : Math.max(value / scale, -1);
      }
    }
    return { values, components, count };
  }

  /* The triangles of the first primitive of the first mesh, one vertex per corner (so that each
   * carries its triangle's flat normal), centred on the bounding box. Expanding the index list
   * also spares WebGL 1 the 32-bit index extension. */
  function readModel(bytes) {
    const glb = readGlb(bytes);
    const gltf = glb.json;
    const primitive = (((gltf.meshes || [])[0] || {}).primitives || [])[0];
    const attributes = (primitive || {}).attributes || {};
    if (attributes.POSITION === undefined) fail('the model has no mesh with positions');
    const mode = primitive.mode === undefined ? 4 : primitive.mode;
    if (mode !== 4) fail('the mesh has mode ' + mode + ', not triangles');
    const read = (index, name) => (index === undefined ? null : readAccessor(gltf, glb.bin, index, name));
    const positions = read(attributes.POSITION, 'POSITION');
    const colours = read(attributes.COLOR_0, 'COLOR_0');
    const indices = read(primitive.indices, 'indices');
    if (positions.components !== 3) fail('POSITION is not a VEC3');
    if (colours && (colours.components < 3 || colours.count !== positions.count)) {
      fail('COLOR_0 does not give one RGB colour per vertex');
    }
    const cornerCount = indices ? indices.count : positions.count;
    const triangleCount = Math.floor(cornerCount / 3);
    if (triangleCount === 0) fail('the mesh has no triangles');

    // Bounding box of the vertices the triangles use.
    const low = [Infinity, Infinity, Infinity];
    const high = [-Infinity, -Infinity, -Infinity];
    for (let corner = 0; corner < triangleCount * 3; corner++) {
      const vertex = indices ? indices.values[corner] : corner;
      if (vertex >= positions.count) fail('corner ' + corner + ' names vertex ' + vertex + ' of ' + positions.count);
      for (let k = 0; k < 3; k++) {
        const value = positions.values[vertex * 3 + k];
        if (!Number.isFinite(value)) fail('vertex ' + vertex + ' has a position that is not a finite number');
        low[k] = Math.min(low[k], value);
        high[k] = Math.max(high[k], value);
      }
    }
    const centre = [0, 1, 2].map((k) => (low[k] + high[k]) / 2);
    const radius = Math.hypot(high[0] - low[0], high[1] - low[1], high[2] - low[2]) / 2 || 1;

    // One vertex per corner: position relative to the centre, colour, the triangle's normal.
    const position = new Float32Array(triangleCount * 9);
    const colour = new Float32Array(triangleCount * 9);
    const normal = new Float32Array(triangleCount * 9);
    const corners = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
    for (let t = 0; t < triangleCount; t++) {
      for (let c = 0; c < 3; c++) {
        const vertex = indices ? indices.values[t * 3 + c] : t * 3 + c;
        for (let k = 0; k < 3; k++) {
          corners[c][k] = positions.values[vertex * 3 + k] - centre[k];
          position[t * 9 + c * 3 + k] = corners[c][k];
          colour[t * 9 + c * 3 + k] = colours ? colours.values[vertex * colours.components + k] : UNCOLOURED[k];
        }
      }
      const n = cross(subtract(corners[1], corners[0]), subtract(corners[2], corners[0]));
      const length = Math.hypot(n[0], n[1], n[2]) || 1;
      for (let c = 0; c < 3; c++) {
        for (let k = 0; k < 3; k++) normal[t * 9 + c * 3 + k] = n[k] / length;
      }
    }
    return { position, colour, normal, vertexCount: triangleCount * 3, radius };
  }

  function fail(text) { throw new Error(text); }
  function subtract(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function clamp(x, low, high) { return Math.min(Math.max(x, low), high); }

  // Drawing -------------------------------------------------------------------------------------

  function compile(gl, type, source) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) fail('a shader: ' + gl.getShaderInfoLog(shader));
    return shader;
  }

  /* Uploads the model and returns draw(camera), which draws one frame. */
  function createRenderer(gl, model) {
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) fail('the shaders: ' + gl.getProgramInfoLog(program));
    gl.useProgram(program);
    for (const name of ['position', 'colour', 'normal']) {
      const location = gl.getAttribLocation(program, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, model[name], gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    }
    const viewProjection = gl.getUniformLocation(program, 'viewProjection');
    const eyeLocation = gl.getUniformLocation(program, 'eye');
    gl.enable(gl.DEPTH_TEST);
    // A room's surfaces face inwards: seen from their front only (glTF's counter-clockwise
    // winding), the near walls drop away from outside and the view is a cut-away, as in room.png.
    // Everything else (a lamp, a flat panel seen from above) is drawn from both sides.
    if (model.cullBack) {
      gl.enable(gl.CULL_FACE);
      gl.cullFace(gl.BACK);
      gl.frontFace(gl.CCW);
    } else {
      gl.disable(gl.CULL_FACE);
    }
    gl.clearColor(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1);

    return function draw(camera) {
      const width = gl.drawingBufferWidth;
      const height = gl.drawingBufferHeight;
      const frame = cameraFrame(camera, model.radius, width / height);
      gl.viewport(0, 0, width, height);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.uniformMatrix4fv(viewProjection, false, frame.matrix);
      gl.uniform3fv(eyeLocation, frame.eye);
      gl.drawArrays(gl.TRIANGLES, 0, model.vertexCount);
    };
  }

  /* Eye position and the column-major matrix P·V for an orbit camera about the origin, z up:
   * the eye at distance d, azimuth φ from +x towards +y, elevation θ above the xy plane. */
  function cameraFrame(camera, radius, aspect) {
    const azimuth = camera.azimuth * Math.PI / 180;
    const elevation = camera.elevation * Math.PI / 180;
    const d = camera.distance;
    const back = [                                                       // camera +z, towards the eye
      Math.cos(elevation) * Math.cos(azimuth), Math.cos(elevation) * Math.sin(azimuth), Math.sin(elevation)];
    const eye = back.map((x) => x * d);
    const right = [-Math.sin(azimuth), Math.cos(azimuth), 0];            // camera +x
    const up = cross(back, right);                                       // camera +y
    const far = d + radius * 1.1;
    const near = Math.max(d - radius * 1.1, radius * 0.002);
    const fy = 1 / Math.tan(FIELD_OF_VIEW / 2);
    const fx = fy / aspect;
    const a = (far + near) / (near - far);
    const b = 2 * far * near / (near - far);
    // Rows of V are right, up, back with translations -right·eye, -up·eye, -back·eye.
    const tr = -dot(right, eye);
    const tu = -dot(up, eye);
    const tb = -dot(back, eye);
    const matrix = new Float32Array([
      fx * right[0], fy * up[0], a * back[0], -back[0],
      fx * right[1], fy * up[1], a * back[1], -back[1],
      fx * right[2], fy * up[2], a * back[2], -back[2],
      fx * tr, fy * tu, a * tb + b, -tb,
    ]);
    return { matrix, eye: new Float32Array(eye) };
  }

  /* The distance at which the bounding sphere fits the narrower field of view, with a margin. */
  function fittingDistance(radius, aspect) {
    const horizontal = 2 * Math.atan(Math.tan(FIELD_OF_VIEW / 2) * aspect);
    return 1.1 * radius / Math.sin(Math.min(FIELD_OF_VIEW, horizontal) / 2);
  }

  // The page ------------------------------------------------------------------------------------

  function showMessage(figure, canvas, text) {
    let message = figure.querySelector('p.view-message');
    if (!message) {
      message = document.createElement('p');
      message.className = 'view-message';
      figure.insertBefore(message, canvas.parentNode === figure ? canvas : figure.firstChild);
    }
    message.textContent = text;
    canvas.style.display = 'none';
  }

  function start() {
    const canvas = document.getElementById('view3d');
    if (!canvas) return;
    const figure = document.getElementById('view') || canvas.parentNode;
    const script = document.getElementById('model');
    if (!script) return showMessage(figure, canvas, 'This report holds no 3D model.');

    let model;
    try {
      const encoding = script.getAttribute('data-encoding');
      if (encoding && encoding !== 'base64') fail('the model is encoded as ' + encoding + ', not base64');
      model = readModel(decodeBase64(script.textContent));
      // data-cull="back": faces are seen from their front only (a room's, which face inwards).
      model.cullBack = script.getAttribute('data-cull') === 'back';
    } catch (error) {
      return showMessage(figure, canvas, 'The 3D model could not be read: ' + error.message + '.');
    }

    const options = { preserveDrawingBuffer: true, antialias: true, alpha: false, depth: true };
    let gl = null;
    try {
      gl = canvas.getContext('webgl2', options) || canvas.getContext('webgl', options) ||
        canvas.getContext('experimental-webgl', options);
    } catch (error) {
      gl = null;
    }
    if (!gl) return showMessage(figure, canvas, 'This browser offers no WebGL, so the 3D view cannot be shown.');

    let draw;
    try {
      draw = createRenderer(gl, model);
    } catch (error) {
      return showMessage(figure, canvas, 'The 3D view could not start: ' + error.message + '.');
    }

    // Camera state, published for whoever wants to check it.
    const aspect = canvas.width / canvas.height;
    const firstDistance = fittingDistance(model.radius, aspect);
    const view = { azimuth: FIRST_VIEW.azimuth, elevation: FIRST_VIEW.elevation, distance: firstDistance, frames: 0 };
    window.lampyrView = view;
    let pending = false;

    function drawNow() {
      pending = false;
      if (!draw || gl.isContextLost()) return;
      draw(view);
      view.frames += 1;
    }
    function redraw() {
      if (pending) return;
      pending = true;
      requestAnimationFrame(drawNow);
    }
    function turn(dx, dy) {
      view.azimuth = ((view.azimuth - dx * DEGREES_PER_PIXEL) % 360 + 540) % 360 - 180;
      view.elevation = clamp(view.elevation + dy * DEGREES_PER_PIXEL, -89, 89);
      redraw();
    }
    function reset() {
      view.azimuth = FIRST_VIEW.azimuth;
      view.elevation = FIRST_VIEW.elevation;
      view.distance = firstDistance;
      redraw();
    }

    // Dragging: pointer events where there are any (mouse, pen and touch), else mouse and touch.
    let last = null;
    const begin = (x, y) => { last = { x, y }; };
    const move = (x, y) => {
      if (!last) return;
      turn(x - last.x, y - last.y);
      last = { x, y };
    };
    const end = () => { last = null; };
    canvas.style.touchAction = 'none';
    canvas.style.cursor = 'grab';
    if (window.PointerEvent) {
      canvas.addEventListener('pointerdown', (event) => {
        if (event.button !== 0) return;
        begin(event.clientX, event.clientY);
        try { canvas.setPointerCapture(event.pointerId); } catch (error) { /* capture is a nicety */ }
        event.preventDefault();
      });
      canvas.addEventListener('pointermove', (event) => move(event.clientX, event.clientY));
      for (const type of ['pointerup', 'pointercancel', 'lostpointercapture']) canvas.addEventListener(type, end);
    } else {
      canvas.addEventListener('mousedown', (event) => {
        if (event.button !== 0) return;
        begin(event.clientX, event.clientY);
        event.preventDefault();
      });
      window.addEventListener('mousemove', (event) => move(event.clientX, event.clientY));
      window.addEventListener('mouseup', end);
      const touch = (handler) => (event) => {
        const one = event.touches.length === 1 ? event.touches[0] : null;
        if (one) handler(one.clientX, one.clientY); else end();
        event.preventDefault();
      };
      canvas.addEventListener('touchstart', touch(begin), { passive: false });
      canvas.addEventListener('touchmove', touch(move), { passive: false });
      canvas.addEventListener('touchend', end);
    }

    // The wheel moves along the line of sight, from a twentieth of the radius to eight times the
    // first distance; wheel lines and pages are taken as 16 and 400 pixels.
    canvas.addEventListener('wheel', (event) => {
      event.preventDefault();
      const pixels = event.deltaY * (event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1);
      const distance = view.distance * Math.exp(pixels * WHEEL_SCALE);
      view.distance = clamp(distance, model.radius * 0.05, firstDistance * 8);
      redraw();
    }, { passive: false });
    canvas.addEventListener('dblclick', reset);

    // A lost context comes back empty: upload the model again.
    canvas.addEventListener('webglcontextlost', (event) => { event.preventDefault(); draw = null; });
    canvas.addEventListener('webglcontextrestored', () => {
      try {
        draw = createRenderer(gl, model);
        redraw();
      } catch (error) {
        showMessage(figure, canvas, 'The 3D view could not start again: ' + error.message + '.');
      }
    });

    // The first frame at once, so that the page shows (and prints) the view without waiting.
    drawNow();
  }

  function startQuietly() {
    try {
      start();
    } catch (error) {
      // Nothing escapes: the rest of the report must work without the view.
    }
  }

  if (document.readyState === 'loading') {
    document.addEventListener('DOMContentLoaded', startQuietly);
  } else {
    startQuietly();
  }
})();
