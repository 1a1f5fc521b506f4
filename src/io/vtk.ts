/**
 * VTK XML writers (ASCII, pure functions returning strings) that ParaView opens: per frame a PolyData (.vtp) of
 * discs (one vertex per disc, with radius, velocity, angle, spin, material, stress as point data: in ParaView,
 * Glyph with a sphere scaled by "radius"), one of contacts (one line per contact, centre to centre or to the wall
 * point, with normal and shear force as cell data: Tube scaled by "normal_force" shows the force chains) and one
 * of walls; a .pvd collection ties them in time (parts 0, 1, 2). Shared by the page and the CLI (`--vtk DIR`).
 * Points are (x, y, 0) in metres. A non-finite number is written as 0 (VTK's ASCII reader rejects "nan").
 */
import type { ContactSnapshot, DiscSnapshot, FrameSnapshot, WallSnapshot } from './snapshot.ts';

function num(v: number): string {
  return Number.isFinite(v) ? String(v) : '0';
}

function dataArray(name: string, type: 'Float64' | 'Int32', components: number, values: string[]): string {
  return `        <DataArray type="${type}" Name="${name}" NumberOfComponents="${components}" format="ascii">\n          ${values.join(' ')}\n        </DataArray>\n`;
}

function scalarArray(name: string, n: number, get: (i: number) => number, type: 'Float64' | 'Int32' = 'Float64'): string {
  const values: string[] = new Array(n);
  for (let i = 0; i < n; i++) values[i] = type === 'Int32' ? String(Math.round(get(i)) | 0) : num(get(i));
  return dataArray(name, type, 1, values);
}

function polyData(body: string): string {
  return `<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n  <PolyData>\n${body}  </PolyData>\n</VTKFile>\n`;
}

function range(n: number, f: (i: number) => number): string[] {
  const out: string[] = new Array(n);
  for (let i = 0; i < n; i++) out[i] = String(f(i));
  return out;
}

/** Discs as vertices with point data. */
export function discsVtp(d: DiscSnapshot): string {
  const n = d.count;
  const points: string[] = [];
  const velocity: string[] = [];
  for (let i = 0; i < n; i++) {
    points.push(`${num(d.x[i])} ${num(d.y[i])} 0`);
    velocity.push(`${num(d.vx[i])} ${num(d.vy[i])} 0`);
  }
  let pointData = scalarArray('radius', n, (i) => d.radius[i])
    + dataArray('velocity', 'Float64', 3, velocity)
    + scalarArray('angle', n, (i) => d.angle[i])
    + scalarArray('spin', n, (i) => d.spin[i])
    + scalarArray('id', n, (i) => i, 'Int32');
  if (d.material) pointData += scalarArray('material', n, (i) => d.material![i], 'Int32');
  if (d.stress) pointData += scalarArray('mean_stress', n, (i) => d.stress![i]);
  if (d.clump) pointData += scalarArray('clump', n, (i) => d.clump![i], 'Int32');
  return polyData(
    `    <Piece NumberOfPoints="${n}" NumberOfVerts="${n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">\n`
    + `      <PointData Scalars="radius" Vectors="velocity">\n${pointData}      </PointData>\n`
    + `      <Points>\n${dataArray('Points', 'Float64', 3, points)}      </Points>\n`
    + `      <Verts>\n${dataArray('connectivity', 'Int32', 1, range(n, (i) => i))}${dataArray('offsets', 'Int32', 1, range(n, (i) => i + 1))}      </Verts>\n`
    + `    </Piece>\n`,
  );
}

function linesVtp(n: number, point: (k: number) => string, cellData: string, scalars: string): string {
  const points: string[] = new Array(n);
  for (let k = 0; k < n; k++) points[k] = point(k);
  return polyData(
    `    <Piece NumberOfPoints="${2 * n}" NumberOfVerts="0" NumberOfLines="${n}" NumberOfStrips="0" NumberOfPolys="0">\n`
    + `      <CellData Scalars="${scalars}">\n${cellData}      </CellData>\n`
    + `      <Points>\n${dataArray('Points', 'Float64', 3, points)}      </Points>\n`
    + `      <Lines>\n${dataArray('connectivity', 'Int32', 1, range(2 * n, (i) => i))}${dataArray('offsets', 'Int32', 1, range(n, (k) => 2 * k + 2))}      </Lines>\n`
    + `    </Piece>\n`,
  );
}

/** Contacts as line cells (two points each) with the forces as cell data. */
export function contactsVtp(c: ContactSnapshot): string {
  const n = c.count;
  return linesVtp(
    n,
    (k) => `${num(c.x1[k])} ${num(c.y1[k])} 0 ${num(c.x2[k])} ${num(c.y2[k])} 0`,
    scalarArray('normal_force', n, (k) => c.normalForce[k])
      + scalarArray('shear_force', n, (k) => c.shearForce[k])
      + scalarArray('wall', n, (k) => c.wall[k], 'Int32')
      + scalarArray('sliding', n, (k) => c.sliding[k], 'Int32'),
    'normal_force',
  );
}

/** Walls as line cells. */
export function wallsVtp(w: WallSnapshot): string {
  const e = w.ends;
  return linesVtp(
    w.count,
    (k) => `${num(e[4 * k])} ${num(e[4 * k + 1])} 0 ${num(e[4 * k + 2])} ${num(e[4 * k + 3])} 0`,
    scalarArray('wall', w.count, (k) => k, 'Int32'),
    'wall',
  );
}

export interface VtkFile {
  name: string;
  text: string;
}

function xmlAttribute(s: string): string {
  return s.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

/** The .pvd collection: for each time, parts 0 (discs), 1 (contacts), 2 (walls). */
export function pvd(entries: { time: number; files: string[] }[]): string {
  const lines = entries.flatMap((e) => e.files.map((file, part) => `    <DataSet timestep="${num(e.time)}" group="" part="${part}" file="${xmlAttribute(file)}"/>`));
  return `<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n  <Collection>\n${lines.join('\n')}${lines.length ? '\n' : ''}  </Collection>\n</VTKFile>\n`;
}

/**
 * Every file of a VTK export of `frames`: `dem2d.pvd` and, per frame k, `discs_k.vtp`, `contacts_k.vtp`,
 * `walls_k.vtp` (k zero-padded to at least 4 digits). Frame times are the snapshots' times (s).
 */
export function vtkSeries(frames: FrameSnapshot[], collectionName = 'dem2d.pvd'): VtkFile[] {
  const digits = Math.max(4, String(Math.max(0, frames.length - 1)).length);
  const files: VtkFile[] = [];
  const entries: { time: number; files: string[] }[] = [];
  frames.forEach((f, k) => {
    const frame = vtkFrame(f, k, digits);
    files.push(...frame);
    entries.push({ time: f.time, files: frame.map((file) => file.name) });
  });
  files.unshift({ name: collectionName, text: pvd(entries) });
  return files;
}

/** Frame k's three files (discs, contacts, walls), k zero-padded to `digits` (the CLI writes them as the run goes). */
export function vtkFrame(f: FrameSnapshot, k: number, digits = 4): VtkFile[] {
  const tag = String(k).padStart(digits, '0');
  return [{ name: `discs_${tag}.vtp`, text: discsVtp(f.discs) }, { name: `contacts_${tag}.vtp`, text: contactsVtp(f.contacts) }, { name: `walls_${tag}.vtp`, text: wallsVtp(f.walls) }];
}
