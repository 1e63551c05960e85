// hfblocks report.html (docs/report.md): the blocks in 3D, coloured by milling direction, with
// an exploded view, a block table, the stage timings and the validation. The page embeds
// everything it needs; report.cpp's loader calls start(THREE, data) with data =
// {decomposition: decomposition.json's content, meshes: [{positions, indices}] (base64 float32
// and uint32, milling frame), colours: {"+x": "#rrggbb", ...}, validation_text, three_version}.

const AXES = ['x', 'y', 'z'];
const DIRECTIONS = ['+x', '-x', '+y', '-y', '+z', '-z'];
// At the slider's end, every block is moved out by this fraction of its distance from the
// model's centre.
const EXPLODE_MAX = 0.8;

function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (name === 'text') node.textContent = value;
    else node.setAttribute(name, value);
  }
  for (const child of children) node.append(child);
  return node;
}

// Four significant digits, without exponent for everyday sizes.
function fmt(value) {
  if (value === undefined || value === null) return '–';
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e-3 && magnitude < 1e7) return String(Number(value.toPrecision(4)));
  return value.toExponential(3);
}

function percent(fraction) {
  return fmt(100 * fraction) + ' %';
}

function decodeBase64(text, ArrayType) {
  const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
  return new ArrayType(bytes.buffer);
}

function extent(box) {
  return box.hi.map((hi, axis) => hi - box.lo[axis]);
}

function axisOf(direction) {
  return AXES.indexOf(direction[1]);
}

// The raw piece a block is milled from: its extent along the milling axis (the height) and
// the two across it, longer first.
function stock(block) {
  const size = extent(block.bounds);
  const axis = axisOf(block.direction);
  const across = size.filter((_, a) => a !== axis).sort((a, b) => b - a);
  return {length: across[0], width: across[1], height: size[axis]};
}

function swatch(colour) {
  const node = element('span', {class: 'swatch'});
  node.style.background = colour;
  return node;
}

// Drag: orbit about the target; right button or shift-drag: pan; wheel: zoom. A press and
// release without movement is a click, passed to onClick with the pointer's position.
class OrbitControls {
  constructor(THREE, camera, canvas, target, distance, onChange, onClick) {
    this.THREE = THREE;
    this.camera = camera;
    this.target = target.clone();
    this.distance = distance;
    this.azimuth = -Math.PI / 3;
    this.elevation = Math.PI / 6;
    this.onChange = onChange;
    this.update();
    let drag = null;
    canvas.addEventListener('contextmenu', (event) => event.preventDefault());
    canvas.addEventListener('pointerdown', (event) => {
      canvas.setPointerCapture(event.pointerId);
      drag = {x: event.clientX, y: event.clientY, moved: 0,
        pan: event.button === 2 || event.shiftKey};
    });
    canvas.addEventListener('pointermove', (event) => {
      if (!drag) return;
      const dx = event.clientX - drag.x;
      const dy = event.clientY - drag.y;
      drag.x = event.clientX;
      drag.y = event.clientY;
      drag.moved += Math.abs(dx) + Math.abs(dy);
      if (drag.pan) this.pan(dx, dy, canvas.clientHeight);
      else this.rotate(dx, dy);
    });
    canvas.addEventListener('pointerup', (event) => {
      if (drag && drag.moved < 4) onClick(event);
      drag = null;
    });
    canvas.addEventListener('wheel', (event) => {
      event.preventDefault();
      this.distance *= Math.exp(event.deltaY * 0.001);
      this.update();
    }, {passive: false});
  }

  rotate(dx, dy) {
    this.azimuth -= dx * 0.008;
    this.elevation = Math.min(1.55, Math.max(-1.55, this.elevation + dy * 0.008));
    this.update();
  }

  pan(dx, dy, height) {
    const scale = 2 * this.distance * Math.tan((this.camera.fov * Math.PI) / 360) / height;
    const right = new this.THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 0);
    const up = new this.THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 1);
    this.target.addScaledVector(right, -dx * scale).addScaledVector(up, dy * scale);
    this.update();
  }

  update() {
    const c = Math.cos(this.elevation);
    const offset = new this.THREE.Vector3(
        c * Math.cos(this.azimuth), c * Math.sin(this.azimuth), Math.sin(this.elevation));
    this.camera.position.copy(this.target).addScaledVector(offset, this.distance);
    this.camera.up.set(0, 0, 1);
    this.camera.lookAt(this.target);
    this.camera.near = this.distance / 100;
    this.camera.far = this.distance * 100;
    this.camera.updateProjectionMatrix();
    this.onChange();
  }
}

// The 3D view: one mesh per block (with its sharp edges drawn), lit from the camera.
class BlockView {
  constructor(THREE, container, data, onSelect) {
    this.THREE = THREE;
    this.container = container;
    this.onSelect = onSelect;
    this.frames = 0;
    this.renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xf3f4f6);
    container.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.1, 1000);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
    const light = new THREE.DirectionalLight(0xffffff, 2.2);
    light.position.set(0.4, 1, 1.5);
    this.camera.add(light);
    this.scene.add(this.camera);
    this.meshes = data.meshes.map((mesh, index) => this.blockMesh(mesh, index, data));
    const bounds = new THREE.Box3();
    for (const mesh of this.meshes) bounds.union(mesh.geometry.boundingBox);
    this.centre = bounds.getCenter(new THREE.Vector3());
    const radius = Math.max(bounds.getSize(new THREE.Vector3()).length() / 2, 1e-9);
    for (const mesh of this.meshes) {
      mesh.userData.offset = mesh.geometry.boundingBox.getCenter(new THREE.Vector3())
          .sub(this.centre);
    }
    this.controls = new OrbitControls(THREE, this.camera, this.renderer.domElement, this.centre,
        1.3 * radius / Math.sin((this.camera.fov * Math.PI) / 360), () => this.requestRender(),
        (event) => this.pick(event));
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  blockMesh(mesh, index, data) {
    const THREE = this.THREE;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position',
        new THREE.BufferAttribute(decodeBase64(mesh.positions, Float32Array), 3));
    geometry.setIndex(new THREE.BufferAttribute(decodeBase64(mesh.indices, Uint32Array), 1));
    geometry.computeBoundingBox();
    geometry.computeVertexNormals();
    // Neighbouring blocks of one direction differ a little in lightness.
    const colour = new THREE.Color(data.colours[data.decomposition.blocks[index].direction]);
    colour.offsetHSL(0, 0, (((index * 5) % 7) - 3) * 0.025);
    const material = new THREE.MeshStandardMaterial({color: colour, flatShading: true,
      roughness: 0.8, metalness: 0, polygonOffset: true, polygonOffsetFactor: 1,
      polygonOffsetUnits: 1});
    const result = new THREE.Mesh(geometry, material);
    result.userData.index = index;
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 30),
        new THREE.LineBasicMaterial({color: 0x222222, transparent: true, opacity: 0.55}));
    result.add(edges);
    this.scene.add(result);
    return result;
  }

  // factor 0: assembled; 1: every block moved out by its own distance from the centre.
  explode(factor) {
    for (const mesh of this.meshes) mesh.position.copy(mesh.userData.offset).multiplyScalar(factor);
    this.requestRender();
  }

  setVisible(direction, visible, blocks) {
    for (const mesh of this.meshes) {
      if (blocks[mesh.userData.index].direction === direction) mesh.visible = visible;
    }
    this.requestRender();
  }

  select(index) {
    for (const mesh of this.meshes) {
      mesh.material.emissive.setHex(mesh.userData.index === index ? 0x444444 : 0x000000);
    }
    this.requestRender();
  }

  pick(event) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const pointer = new this.THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
        -((event.clientY - rect.top) / rect.height) * 2 + 1);
    const raycaster = new this.THREE.Raycaster();
    raycaster.setFromCamera(pointer, this.camera);
    const hits = raycaster.intersectObjects(this.meshes.filter((m) => m.visible), false);
    this.onSelect(hits.length > 0 ? hits[0].object.userData.index : null);
  }

  resize() {
    const width = Math.max(this.container.clientWidth, 1);
    const height = Math.max(this.container.clientHeight, 1);
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      this.frames += 1;
      document.body.dataset.frames = String(this.frames);
    });
  }
}

function table(headers, rows) {
  const head = element('tr', {}, ...headers.map((h) => element('th', {text: h})));
  return element('table', {}, element('thead', {}, head), element('tbody', {}, ...rows));
}

function legend(data, counts, view) {
  const list = element('ul', {id: 'legend'});
  for (const direction of DIRECTIONS) {
    const colour = data.colours[direction];
    if (!counts[direction]) continue;
    const box = element('input', {type: 'checkbox', 'data-direction': direction});
    box.checked = true;
    box.addEventListener('change',
        () => view.setVisible(direction, box.checked, data.decomposition.blocks));
    list.append(element('li', {}, element('label', {}, box, swatch(colour),
        `${direction}: ${counts[direction]} block${counts[direction] === 1 ? '' : 's'}`)));
  }
  return list;
}

function blockRow(block, index, data, unit) {
  const size = extent(block.bounds);
  const row = element('tr', {'data-block': String(index)},
      element('td', {text: String(index)}),
      element('td', {class: 'text'}, swatch(data.colours[block.direction]), ' ', block.direction),
      element('td', {text: size.map(fmt).join(' × ')}),
      element('td', {text: fmt(stock(block).height)}),
      element('td', {text: fmt(block.volume)}),
      element('td', {text: String(block.faces)}));
  row.title = `block ${index}: ${block.direction}, sizes in ${unit}`;
  return row;
}

function selectionPanel(block, index, data, manifest) {
  const unit = manifest.unit;
  const s = stock(block);
  const solid = manifest.validation ? manifest.validation.solid.volume : 0;
  const rows = [
    ['direction', `${block.direction} (the tool comes from the ${block.direction} side)`],
    ['size x × y × z', `${extent(block.bounds).map(fmt).join(' × ')} ${unit}`],
    ['stock', `${fmt(s.length)} × ${fmt(s.width)} ${unit}, ${fmt(s.height)} ${unit} high`],
    ['volume', `${fmt(block.volume)} ${unit}³` + (solid > 0 ? ` (${percent(block.volume / solid)
    } of the model)` : '')],
    ['base plane', `${block.direction[1]} = ${fmt(block.base)} ${unit}`],
    ['processing order', String(block.order)],
    ['neighbours', block.neighbours.length ? block.neighbours.join(', ') : 'none'],
    ['faces', String(block.faces)],
    ['file', block.file],
  ];
  return [
    element('h2', {}, swatch(data.colours[block.direction]), ` Block ${index}`),
    table(['', ''], rows.map(([name, value]) => element('tr', {},
        element('td', {text: name}), element('td', {class: 'text', text: value})))),
  ];
}

function summarySection(manifest) {
  const f = manifest.figures;
  const rows = [
    ['input', manifest.input],
    ['unit', manifest.unit],
    ['orientation', manifest.options.orientation],
    ['faces (refined)', `${f.faces} (${f.refined_faces} refined)`],
    ['candidate boxes', `${f.candidate_boxes} (${f.shrunk_boxes} shrunk)`],
    ['chosen boxes', `${f.chosen_boxes} (${f.cover_status}, lower bound ${f.cover_lower_bound})`],
    ['conflicts / cycles / splits', `${f.conflict_edges} / ${f.cycles} / ${f.splits}`],
    ['blocks', String(f.blocks)],
    ['inner pieces dropped', `${f.inner_pieces} (${fmt(f.inner_volume)} ${manifest.unit}³)`],
    ['films dropped', String(f.films ?? 0)],
    ...faithfulnessRows(manifest),
    ...simplifyRows(manifest),
  ];
  return Object.assign(table(['', ''], rows.map(([name, value]) => element('tr', {},
      element('td', {text: name}), element('td', {class: 'text', text: String(value)})))),
      {id: 'summary'});
}

// A smoothed or blunted copy was decomposed: the blocks make a surface that differs from the
// input, by the deviation shown (decomposition.json faithfulness).
function faithfulnessRows(manifest) {
  const f = manifest.faithfulness;
  if (!f) return [];
  const d = f.deviation;
  const rows = [
    ['decomposed copy', f.smoothed_mesh],
    ['deviation from the input', `max ${fmt(d.max_relative * d.diagonal)} ${manifest.unit} ` +
        `(${fmt(d.max_relative)} of the diagonal), mean ${fmt(d.mean_relative)} of it`],
  ];
  const b = f.blunting;
  if (b && b.rounds > 0) {
    rows.push(['sharp folds blunted', `${b.folded_faces} triangles; ${b.moved_vertices} ` +
        `vertices moved by up to ${fmt(b.largest_move)} ${manifest.unit}`]);
  }
  if (b && b.smooth_iterations > 0) {
    rows.push(['surface smoothed for the folds', `${b.smooth_iterations} Taubin iterations`]);
  }
  if (b && b.refined_faces > 0) {
    rows.push(['triangles split for the folds', `${b.refined_faces} triangles more`]);
  }
  if (b && b.remeshed_faces > 0) {
    rows.push(['surface remeshed for the folds', `${b.remeshed_faces} triangles`]);
  }
  return rows;
}

// --simplify: what the input as it is and each smoothing scale gave, and which was kept
// (decomposition.json simplify_trials).
function simplifyRows(manifest) {
  const trials = manifest.simplify_trials;
  if (!trials) return [];
  const describe = (t) => {
    const surface = t.iterations === 0 ? 'as it is' :
        `scale ${t.scale} (${t.iterations} Taubin iterations)`;
    const result = !t.completed ? 'refused' :
        `${t.blocks}${t.valid ? '' : ' invalid'} blocks` +
            (t.deviation > 0 ? `, within ${fmt(t.deviation)} of the diagonal` : '');
    return `${t.chosen ? 'kept: ' : ''}${surface}: ${result}`;
  };
  return [['simplified (--simplify)', trials.map(describe).join('; ')]];
}

// Stages in pipeline order (decomposition.json lists them alphabetically), then any others.
const STAGES = ['orient', 'fields', 'grow', 'cover', 'resolve', 'blocks', 'merge', 'validate'];

function timingsSection(manifest) {
  const rank = (stage) => (STAGES.includes(stage) ? STAGES.indexOf(stage) : STAGES.length);
  const timings = Object.entries(manifest.timings_seconds).filter(([stage]) => stage !== 'total')
      .sort(([a], [b]) => rank(a) - rank(b) || a.localeCompare(b));
  const longest = Math.max(...timings.map(([, s]) => s), 1e-9);
  const rows = timings.map(([stage, seconds]) => {
    const bar = element('span', {class: 'bar'});
    bar.style.width = `${Math.round((120 * seconds) / longest)}px`;
    return element('tr', {}, element('td', {text: stage}), element('td', {text: seconds.toFixed(2)}),
        element('td', {class: 'text'}, bar));
  });
  rows.push(element('tr', {}, element('th', {text: 'total'}),
      element('th', {text: manifest.timings_seconds.total.toFixed(2)}), element('th')));
  return table(['stage', 'seconds', ''], rows);
}

function validationSection(manifest, data) {
  const v = manifest.validation;
  if (!v) return [element('p', {text: 'Not validated.'})];
  const rows = [
    ['verdict', v.valid ? 'VALID' : `INVALID (${v.failures.length} failures)`],
    ['blocks', String(v.block_count)],
    ['all blocks together', `${percent(v.total_block_relative)} of the model's volume`],
    ['smallest block', `${percent(v.smallest_block_relative)} of the model's volume`],
    ['overlap', `${percent(v.overlap.relative)} of the volume (${v.overlap.pairs_tested} pairs)`],
    ['surface not covered', percent(v.coverage.uncovered_fraction)],
    ['block surface outside the model', percent(v.containment.outside_fraction)],
  ];
  const result = [table(['', ''], rows.map(([name, value]) => element('tr', {},
      element('td', {text: name}), element('td', {class: 'text', text: value}))))];
  result[0].querySelector('tbody td.text').className = v.valid ? 'text valid' : 'text invalid';
  if (v.failures.length) {
    result.push(element('ul', {}, ...v.failures.map((failure) => element('li', {
      text: `${failure.block === null ? 'all' : 'block ' + failure.block}: ${failure.message}`}))));
  }
  if (data.validation_text) {
    result.push(element('details', {}, element('summary', {text: 'full validation report'}),
        element('pre', {text: data.validation_text})));
  }
  return result;
}

export function start(THREE, data) {
  const manifest = data.decomposition;
  const blocks = manifest.blocks;
  const counts = {};
  for (const block of blocks) counts[block.direction] = (counts[block.direction] || 0) + 1;

  const view = element('div', {id: 'view'});
  const side = element('div', {id: 'side'});
  document.body.append(element('div', {id: 'app'}, view, side));
  const selection = element('div', {id: 'selection'});
  view.append(selection);

  const tableRows = blocks.map((block, index) => blockRow(block, index, data, manifest.unit));
  let blockView = null;
  const select = (index) => {
    blockView.select(index);
    selection.replaceChildren(
        ...(index === null ? [] : selectionPanel(blocks[index], index, data, manifest)));
    tableRows.forEach((row, i) => row.classList.toggle('selected', i === index));
    document.body.dataset.selected = index === null ? '' : String(index);
  };
  blockView = new BlockView(THREE, view, data, select);
  tableRows.forEach((row, index) => row.addEventListener('click', () => select(index)));

  const valid = manifest.validation ? manifest.validation.valid : false;
  const slider = element('input', {id: 'explode', type: 'range', min: '0', max: '100', value: '0'});
  slider.addEventListener('input', () => blockView.explode(EXPLODE_MAX * Number(slider.value) / 100));
  const name = manifest.input.split(/[\\/]/).pop();
  view.append(element('div', {id: 'overlay'},
      element('h1', {text: name}),
      element('div', {}, element('span', {id: 'block-count', text: String(blocks.length)}),
          ` block${blocks.length === 1 ? '' : 's'}, `,
          element('span', {class: valid ? 'valid' : 'invalid', text: valid ? 'valid' : 'NOT valid'})),
      legend(data, counts, blockView),
      element('div', {id: 'explode-row'}, element('label', {for: 'explode', text: 'exploded'}),
          slider),
      element('div', {id: 'hint',
        text: 'drag: turn · right-drag: move · wheel: zoom · click a block'})));

  side.append(
      element('h2', {text: 'Decomposition'}), summarySection(manifest),
      element('h2', {text: `Blocks (sizes in ${manifest.unit})`}),
      Object.assign(table(['#', 'dir', 'size x × y × z', 'height', 'volume', 'faces'], tableRows),
          {id: 'blocks'}),
      element('h2', {text: 'Stage timings'}), timingsSection(manifest),
      element('h2', {text: 'Validation'}), ...validationSection(manifest, data),
      element('p', {id: 'credits',
        text: `${manifest.generator}, three.js ${data.three_version}`}));
  document.body.dataset.ready = 'true';
}
