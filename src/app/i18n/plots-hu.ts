/**
 * The speed-against-error study's pictures (public/plots/*.svg, written in English by `npm run bench:accuracy`
 * through bench/svg-plot.ts) in Hungarian: every text of a picture through `STUDY_HU` (its titles, axes and knobs),
 * a seed spread's and a standard error's sentence by their patterns, and decimal points as commas. The pictures stay English files; the page
 * shows a translated copy. A text not in the table stays as the study wrote it, and a page test fails on it.
 */

export const STUDY_HU: Record<string, string> = {
  'head-on impact': 'frontális ütközés',
  'oblique impact': 'ferde ütközés',
  'rolling on an incline': 'gördülés a lejtőn',
  'sliding on an incline': 'csúszás a lejtőn',
  'wave speed in a chain': 'hullámsebesség egy korongláncban',
  'modulus of a bonded hexagonal lattice': 'kötött hatszöges rács modulusa',
  'wall load of a settled column (Janssen)': 'nyugvó oszlop padlóterhelése (Janssen)',
  'angle of repose of a heap': 'halom rézsűszöge',
  'discharge rate of a silo (Beverloo)': 'siló kifolyási sebessége (Beverloo)',
  'peak friction angle of a dense sand (biaxial test)': 'tömör homok csúcs súrlódási szöge (kétirányú vizsgálat)',
  'tensile strength of a bonded disc (Brazilian test)': 'kötött korong húzószilárdsága (Brazil-vizsgálat)',
  'critical-state friction angle of a dense sand (biaxial test)': 'tömör homok kritikus állapotbeli súrlódási szöge (kétirányú vizsgálat)',
  'critical-state friction angle of a loose sand (biaxial test)': 'laza homok kritikus állapotbeli súrlódási szöge (kétirányú vizsgálat)',
  'dilatancy angle of a dense sand (biaxial test)': 'tömör homok dilatanciaszöge (kétirányú vizsgálat)',
  'vertical stress under the tyres of a pavement': 'függőleges feszültség az útpálya kerekei alatt',
  'particle-steps (cost)': 'korong-lépések (költség)',
  'relative error against the reference': 'relatív hiba a referenciához képest',
  'time step dt/dt_crit': 'időlépés dt/dt_krit',
  'stiffness softening s_k': 'merevség csökkentése s_k',
  'mass scaling s_m': 'tömegskálázás s_m',
  'local damping alpha': 'lokális csillapítás α',
  'equilibrium ratio': 'egyensúlyi küszöb',
  'grain upscaling u': 'szemcsenagyítás u',
  ref: 'referencia',
};

/** One text of a study picture in Hungarian. */
export function studyTextHu(text: string): string {
  const known = STUDY_HU[text];
  if (known !== undefined) return known;
  const spread = /^seed spread (\S+) %$/.exec(text);
  if (spread) return `${spread[1].replace('.', ',')} % szórás 5 halmaz között`;
  // a seed mean's standard error (the granular questions' answers are means over 5 packings)
  const error = /^standard error (\S+) %$/.exec(text);
  if (error) return `az átlag standard hibája ${error[1].replace('.', ',')} %`;
  // a number (a knob's setting, a tick) with a decimal comma
  return /^[≤\d.e+-]+( %)?$/.test(text) ? text.replace(/(\d)\.(\d)/g, '$1,$2') : text;
}

/** A study picture's SVG text with its texts in Hungarian (the markup as written: only text nodes change). */
export function studySvgHu(svg: string): string {
  return svg.replace(/(<text\b[^>]*>)([^<]*)(<\/text>)/g, (_, open: string, text: string, close: string) => `${open}${escapeXml(studyTextHu(unescapeXml(text)))}${close}`);
}

function unescapeXml(text: string): string {
  return text.replace(/&lt;/g, '<').replace(/&gt;/g, '>').replace(/&amp;/g, '&');
}

function escapeXml(text: string): string {
  return text.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}
