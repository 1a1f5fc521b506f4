/**
 * The teacher's notes of the page: the section of docs/teachers.md whose `<!-- scene: FILE -->` marker names the
 * preset on screen, parsed into paragraphs and lists with bold and italic spans (the small Markdown that file
 * uses), for the page to build with text nodes (no HTML is parsed). One source for the doc and the page, per language.
 */
import source from '../../docs/teachers.md?raw';
import sourceHu from '../../docs/teachers.hu.md?raw';

/** The notes' text in each page language (docs/teachers.hu.md mirrors docs/teachers.md section by section). */
export const TEACHER_SOURCES = { en: source, hu: sourceHu } as const;

export interface Span { text: string; bold: boolean; italic: boolean }
export type Block = { kind: 'p'; spans: Span[] } | { kind: 'ul'; items: Span[][] };
export interface TeacherNotes { title: string; blocks: Block[] }

/** **bold** and *italic* spans of one line of text. */
export function spans(text: string): Span[] {
  const out: Span[] = [];
  const re = /\*\*([^*]+)\*\*|\*([^*]+)\*/g;
  let last = 0;
  for (let m = re.exec(text); m !== null; m = re.exec(text)) {
    if (m.index > last) out.push({ text: text.slice(last, m.index), bold: false, italic: false });
    out.push(m[1] !== undefined ? { text: m[1], bold: true, italic: false } : { text: m[2], bold: false, italic: true });
    last = m.index + m[0].length;
  }
  if (last < text.length) out.push({ text: text.slice(last), bold: false, italic: false });
  return out;
}

/** The notes for a preset file (e.g. "silo.json"), or null if docs/teachers.md has none for it. */
export function teacherNotes(file: string, text: string = source): TeacherNotes | null {
  const sections = text.split(/^## /m).slice(1);
  for (const section of sections) {
    const lines = section.split('\n');
    const markers = lines.filter((l) => /^<!-- scene: .* -->$/.test(l.trim())).flatMap((l) => l.trim().slice(12, -4).split(/\s+/));
    if (!markers.includes(file)) continue;
    const blocks: Block[] = [];
    let paragraph: string[] = [];
    let list: string[] | null = null;
    const flush = () => {
      if (paragraph.length > 0) blocks.push({ kind: 'p', spans: spans(paragraph.join(' ')) });
      paragraph = [];
      if (list !== null) blocks.push({ kind: 'ul', items: list.map(spans) });
      list = null;
    };
    for (const raw of lines.slice(1)) {
      const line = raw.trim();
      if (line.startsWith('<!--')) continue;
      if (line === '') { flush(); continue; }
      if (line.startsWith('- ')) {
        if (paragraph.length > 0) { blocks.push({ kind: 'p', spans: spans(paragraph.join(' ')) }); paragraph = []; }
        (list ??= []).push(line.slice(2));
      } else if (list !== null) {
        list[list.length - 1] += ` ${line}`;
      } else {
        paragraph.push(line);
      }
    }
    flush();
    return { title: lines[0].trim(), blocks };
  }
  return null;
}
