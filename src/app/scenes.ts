/** The preset scenes of the picker: files in public/scenes/ (fetched from the page's own origin) and their labels. */
import type { StringKey } from './i18n/index.ts';

export const PRESETS: { file: string; label: StringKey }[] = [
  { file: 'pile.json', label: 'scenePile' },
  { file: 'heap.json', label: 'sceneHeap' },
  { file: 'clumps.json', label: 'sceneClumps' },
  { file: 'hex-load.json', label: 'sceneHexLoad' },
  { file: 'slope.json', label: 'sceneSlope' },
  { file: 'cradle.json', label: 'sceneCradle' },
  { file: 'two-discs.json', label: 'sceneTwoDiscs' },
  { file: 'bounce.json', label: 'sceneBounce' },
  { file: 'chain.json', label: 'sceneChain' },
  { file: 'brazilian.json', label: 'sceneBrazilian' },
  { file: 'biaxial-dense.json', label: 'sceneBiaxialDense' },
  { file: 'biaxial-loose.json', label: 'sceneBiaxialLoose' },
  { file: 'silo.json', label: 'sceneSilo' },
  { file: 'pavement.json', label: 'scenePavement' },
  { file: 'pavement-cycles.json', label: 'sceneCycles' },
  { file: 'sandbox.json', label: 'sceneSandbox' },
];
