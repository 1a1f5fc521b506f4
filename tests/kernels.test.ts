// The generated contact loops (src/engine/kernels.generated.ts, `npm run kernels` from src/laws/): the committed
// file is what the generator writes now, and on every preset the specialised loop gives the general loop's bits
// (positions, velocities, spins and angles after 60 steps with the ledger and the ratio read every 7th step).
import { readFileSync, readdirSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { generatedFile } from '../tools/kernels.ts';
import { parseSceneText } from '../src/scenes/load.ts';
import { Simulation } from '../src/engine/simulation.ts';
import { stateHash } from '../src/engine/hash.ts';

describe('generated contact loops', () => {
  it('src/engine/kernels.generated.ts is what the laws make (else: npm run kernels)', () => {
    expect(generatedFile().stale).toBe(false);
  });

  const dir = new URL('../public/scenes/', import.meta.url);
  const presets = readdirSync(dir).filter((f) => f.endsWith('.json'));
  let specialised = 0;
  for (const file of presets) {
    it(`${file}: the loop it runs gives the general loop's bits`, () => {
      const text = readFileSync(new URL(file, dir), 'utf8');
      const run = (generalKernel: boolean) => {
        const sim = new Simulation(parseSceneText(text), { ledger: true, generalKernel });
        const seen: unknown[] = [];
        for (let n = 0; n < 60; n++) {
          const s = sim.step({ particles: false, energy: true, walls: true }, n % 7 === 0);
          if (s) seen.push(s.ratio, s.energy);
        }
        return { sim, hash: stateHash(sim), seen };
      };
      const a = run(false), b = run(true);
      // every combination of laws the presets use has its loop; only bonded and Burgers scenes run the general one
      const plain = a.sim.bonds === null && !a.sim.flags.burgers;
      expect(a.sim.contactKernel === 'general', `${file}: ${a.sim.contactKernel}`).toBe(!plain);
      if (a.sim.contactKernel !== 'general') specialised++;
      expect(a.hash).toBe(b.hash);
      expect(a.seen).toEqual(b.seen);
    });
  }
  it('all but the bonded and Burgers presets run a specialised loop', () => {
    expect(specialised).toBe(presets.length - 3); // the Brazilian disc (bonds), the pavement and its passes (bonds, Burgers)
  });
});
