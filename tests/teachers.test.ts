// The teacher's notes in the page (issue 7: "the teacher texts are in the page"): docs/teachers.md, one section
// per preset, found by its scene marker and parsed for the page (src/app/teachers.ts).
import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { PRESETS } from '../src/app/scenes.ts';
import { spans, teacherNotes } from '../src/app/teachers.ts';

const text = readFileSync(new URL('../docs/teachers.md', import.meta.url), 'utf8');

describe("the teacher's notes", () => {
  it('every preset of the picker has its section, with a title and text', () => {
    for (const { file } of PRESETS) {
      const notes = teacherNotes(file, text);
      expect(notes, file).not.toBeNull();
      expect(notes!.title.length).toBeGreaterThan(3);
      expect(notes!.blocks.length).toBeGreaterThan(0);
    }
    expect(teacherNotes('no-such-scene.json', text)).toBeNull();
  });

  it('keep paragraphs, list items (with their continued lines) and bold or italic spans', () => {
    const doc = '## Title\n<!-- scene: a.json -->\n\nOne **bold** and *italic*\nline.\n\n- first item\n  goes on\n- second\n';
    const notes = teacherNotes('a.json', doc)!;
    expect(notes.title).toBe('Title');
    expect(notes.blocks).toEqual([
      { kind: 'p', spans: spans('One **bold** and *italic* line.') },
      { kind: 'ul', items: [spans('first item goes on'), spans('second')] },
    ]);
    expect(spans('One **bold** and *italic* line.')).toEqual([
      { text: 'One ', bold: false, italic: false }, { text: 'bold', bold: true, italic: false },
      { text: ' and ', bold: false, italic: false }, { text: 'italic', bold: false, italic: true },
      { text: ' line.', bold: false, italic: false },
    ]);
  });

  it('the bundled text is docs/teachers.md (the page and the doc are one source)', () => {
    expect(teacherNotes('silo.json')).toEqual(teacherNotes('silo.json', text));
  });
});
