/**
 * The loader's and the engine's messages in Hungarian where their form is known (the loader's generic forms: a
 * type, a range, a missing or unknown key, a choice, the version, the bytes), so that a Hungarian page names the
 * field and the reason in Hungarian. A message of no known form is shown as written, marked "(angolul)": the
 * engine's specific texts (guards, physical bounds) stay English rather than being guessed at.
 */
const TYPES: Record<string, string> = {
  number: 'szám',
  int: 'egész szám',
  string: 'szöveg',
  boolean: 'logikai érték (true vagy false)',
  array: 'lista',
  tuple: 'lista',
  object: 'objektum',
  record: 'objektum',
  null: 'null',
  undefined: 'semmi',
};
const type = (t: string) => TYPES[t] ?? t;

const FORMS: [RegExp, (...groups: string[]) => string][] = [
  [/^Too small: expected (?:number|int) to be >=(.+)$/, (v) => `legalább ${v} legyen`],
  [/^Too small: expected (?:number|int) to be >(.+)$/, (v) => `nagyobb legyen, mint ${v}`],
  [/^Too big: expected (?:number|int) to be <=(.+)$/, (v) => `legfeljebb ${v} lehet`],
  [/^Too big: expected (?:number|int) to be <(.+)$/, (v) => `kisebb legyen, mint ${v}`],
  [/^Too small: expected (?:array|string) to have >=(\d+) (?:items|characters)$/, (n) => `legalább ${n} elem kell`],
  [/^Too big: expected (?:array|string) to have <=(\d+) (?:items|characters)$/, (n) => `legfeljebb ${n} elem lehet`],
  [/^expected (\w+), received (\w+) \(numbers must be finite\)$/, (a, b) => `${type(a)} kell, de ${type(b)} áll itt (a számok végesek legyenek)`],
  [/^expected (\w+), received (\w+)$/, (a, b) => `${type(a)} kell, de ${type(b)} áll itt`],
  [/^required \(a (\w+)\), missing$/, (a) => `kötelező (${type(a)}), de hiányzik`],
  [/^unknown keys? (.+)$/, (k) => `ismeretlen kulcs: ${k}`],
  [/^unknown material (.+)$/, (m) => `ismeretlen anyag: ${m}`],
  [/^Invalid option: expected one of (.+)$/, (o) => `a megengedett értékek egyike kell: ${o.split('|').join(', ')}`],
  [/^Invalid discriminator value\. Expected (.+)$/, (o) => `a megengedett fajták egyike kell: ${o.split(' | ').join(', ')}`],
  [/^matches none of the allowed forms$/, () => 'egyik megengedett formának sem felel meg'],
  [/^unknown version (.+): this program reads version (\d+)$/, (v, n) => `ismeretlen változat: ${v}; ez a program a(z) ${n}. változatot olvassa`],
  [/^at least one material$/, () => 'legalább egy anyag kell'],
  [/^a wall needs two distinct end points at least (.+) m apart$/, (d) => `a falnak két különböző végpont kell, legalább ${d} m távolságra`],
  [/^not valid JSON: (.+)$/, (why) => `nem érvényes JSON (${why})`],
  [/^not UTF-8: invalid byte (0x[0-9a-f]{2}) at byte offset (\d+)$/, (b, n) => `nem UTF-8: érvénytelen bájt (${b}) a(z) ${n}. bájtnál`],
  [/^the (scene|file) is (\d+) (characters|bytes): more than the cap of (\d+)$/, (_w, n, u, cap) => `${n} ${u === 'bytes' ? 'bájt' : 'karakter'}: több a megengedett ${cap}-nál`],
];

/** The message in Hungarian where its form is known; else as written, marked as English. */
export function messageHu(message: string): string {
  for (const [form, say] of FORMS) {
    const m = form.exec(message);
    if (m) return say(...m.slice(1));
  }
  return `${message} (angolul)`;
}
