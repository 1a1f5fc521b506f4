/**
 * The Hungarian texts of the preset scenes: each file's `name` and `description` (keyed by the file name in
 * public/scenes/, as src/app/scenes.ts lists them) and the materials' names as a legend shows them (keyed by the
 * material keys of the scene files). The scene files stay in English; the page shows these in its Hungarian view.
 */

export const SCENES_HU: Record<string, { name: string; description: string }> = {
  'pile.json': {
    name: 'halom',
    description: 'Hatszáz homokszem hullik egy dobozba, és nyugalomba jut. Figyeljük az erőláncokat: a súly néhány '
      + 'erős úton halad lefelé, nem egyenletesen, minden szemcsén át.',
  },
  'heap.json': {
    name: 'megálló halom',
    description: 'A padlóra öntött szemcsékből halom képződik. Gördülési ellenállással a halom meredek rézsűvel '
      + 'megáll; ha a gördülési súrlódást 0-ra állítjuk, szinte laposra terül szét: a kerek szemcsék gördülnek, '
      + 'a valódiak nem.',
  },
  'clumps.json': {
    name: 'miért meredekebb a valódi homok',
    description: 'Három, egyenként 120 szemcséből álló oszlop omlik le egy érdes padlóra. Balra kerek korongok: '
      + 'gördülnek, és a halom szinte laposra terül. Középen összetett szemcsék (clump), mindegyik két, egymásba '
      + 'lógó, mereven összekapcsolt korong, ugyanakkora, mint a kerek szemcsék; hogy elforduljon, az összetett '
      + 'szemcsének meg kell emelnie a másik felét, ezért a halom kb. 25 fokos rézsűvel megáll. Jobbra kerek korongok '
      + '0,3-es gördülési ellenállással: ezzel a rövidítéssel pótolja a legtöbb modell a valódi szemcsék alakját. A '
      + 'valódi homok azért áll meredeken, mert szemcséi nem kerekek, és egymásba akadnak.',
  },
  'hex-load.json': {
    name: 'hatszöges pakolás terhelés alatt',
    description: 'Egyforma korongok tökéletes hatszöges pakolása egy réteg nehéz korongot hordoz. Szabályos '
      + 'pakolásban a súly a rács három iránya mentén oszlik el, ezért az erőláncok háromszöghálót alkotnak, '
      + 'szemben a rendezetlen halommal. Figyeljük meg, ahogy a padlóra ható erő beáll a teljes súlyra, a '
      + 'kiegyensúlyozatlan erőhányad pedig csökken, miközben a pakolás nyugalomba jut.',
  },
  'slope.json': {
    name: 'gördülés és csúszás a lejtőn',
    description: 'Két egyforma korong egyszerre indul két egyforma lejtőn. A felső korongra súrlódás hat, és '
      + 'gördül; az alsó súrlódásmentes, és csúszik. A csúszó korong ér le előbb: elvesztett magassága teljes '
      + 'egészében lejtő menti mozgássá válik, a gördülő korongnak viszont forgásba is kell jönnie (mozgási '
      + 'energiájának harmada a forgásé). Ez látszik, ha „A korongok színe: forgás”.',
  },
  'cradle.json': {
    name: 'Newton-inga',
    description: 'Egy korong nekiütközik öt egymáshoz érő korong sorának, gravitáció, súrlódás és csillapítás '
      + 'nélkül, két fal között. Lineáris rugókkal a lökés nem adódik át olyan tisztán, mint a játékban: az utolsó '
      + 'korong távozik a leggyorsabban, de kicsit a többi is tovább mozog. Az energia állandó marad (figyeljük az '
      + 'energiamérleget), miközben a mozgás minden ütközéssel több korongra terjed szét.',
  },
  'two-discs.json': {
    name: 'két korong',
    description: 'Két egyforma üvegkorong frontális ütközése, gravitáció nélkül: ütközési tényező és '
      + 'érintkezési idő.',
  },
  'bounce.json': {
    name: 'pattogás és ütközési tényező',
    description: 'Négy egyforma korong esik ugyanabból a magasságból a padlóra; mindegyik más anyagból van, saját '
      + 'e ütközési tényezővel (balról jobbra 0,9; 0,7; 0,5; 0,3). Minden pattanás az ütközési sebesség e-szeresét '
      + 'adja vissza, így a visszapattanás magassága az ejtési magasság e^2-szerese: 81 %, 49 %, 25 % és 9 %. (A '
      + 'kontaktus csillapítója nem tud húzni, ezért erős csillapításnál a mért e kicsit nagyobb a névlegesnél.)',
  },
  'chain.json': {
    name: 'hullám egy korongláncban',
    description: 'Egy acélkorong nekiütközik 60 egymáshoz érő korong egyenes láncának, gravitáció, súrlódás és '
      + 'csillapítás nélkül. Egy hullámimpulzus fut végig a láncon, közel d sqrt(k/m) sebességgel (d a korongok '
      + 'távolsága, k a kontaktus merevsége, m egy korong tömege), itt 28,6 m/s-mal: sokkal gyorsabban, mint '
      + 'bármelyik korong mozog. A hullámfront mögött az impulzus fodrok sorává terül szét (a lánc diszperzív), az '
      + 'utolsó korong pedig elrepül.',
  },
  'brazilian.json': {
    name: 'Brazil-vizsgálat',
    description: 'Kötött kőzetkorong (párhuzamos kötések, lelapított végek) két terhelőlap között, függőleges '
      + 'átmérője mentén összenyomva. A terhelés függőlegesen összenyomja a korongot, a Poisson-hatás és a korong '
      + 'alakja miatt pedig vízszintesen széthúzza: a kötések a terhelt átmérő mentén húzásra tönkremennek, és a '
      + 'korong kettéhasad. A terhelőlap-erő P csúcsértékéből adódik a közvetett (hasító-) húzószilárdság, '
      + '2 P / (pi D t). Mindkét lapos vég szemcséi egy-egy terhelőlaphoz vannak ragasztva, és azzal együtt '
      + 'mozognak (a grafikon terhelőlap-erői maguk a terhelés); a középső mérőkör a feszültséget méri.',
  },
  'biaxial-dense.json': {
    name: 'kétirányú nyomóvizsgálat (tömör)',
    description: 'Tömör homokminta rögzített padló és bal oldali fal között. A jobb oldali fal szervovezérelt: '
      + '100 kPa-on tartja az oldalnyomást, miközben a fedőlapot állandó sebességgel lefelé toljuk. A tömör minta '
      + 'egy csúcsig egyre jobban ellenáll, majd egy nyírósáv kialakulásával felpuhul, a térfogata pedig nő '
      + '(dilatancia): a szemcséknek át kell mászniuk egymáson, hogy elmozdulhassanak. Végül mindkét minta közel '
      + 'ugyanahhoz a súrlódási szöghöz jut: a homok kritikus állapotához.',
  },
  'biaxial-loose.json': {
    name: 'kétirányú nyomóvizsgálat (laza)',
    description: 'Laza homokminta rögzített padló és bal oldali fal között. A jobb oldali fal szervovezérelt: '
      + '100 kPa-on tartja az oldalnyomást, miközben a fedőlapot állandó sebességgel lefelé toljuk. A laza mintának '
      + 'nincs csúcsa: lassan felkeményedik, a térfogata pedig csökken, ahogy a szemcsék a hézagokba hullanak. '
      + 'Végül mindkét minta közel ugyanahhoz a súrlódási szöghöz jut: a homok kritikus állapotához.',
  },
  'silo.json': {
    name: 'siló és garat',
    description: 'Magas acéltartályban nyugvó szemcsék; a padló középen kinyílik (5 szemcseátmérőnyi szélességben). '
      + 'A falak súrlódással viselik a súly egy részét (Janssen): a padló közelében a nyomás sokkal kisebb, mint a '
      + 'fölötte lévő szemcsék súlya, ezért a kifolyás nem függ attól, mennyire tele van a siló. A hozam állandó '
      + '(Beverloo: 2D-ben a nyílás szélességének 3/2-edik hatványával nő). A kieső szemcséket a program '
      + 'megszámolja és eltávolítja.',
  },
  'pavement.json': {
    name: 'hajlékony útpályaszerkezet ikerabroncs alatt',
    description: 'A kiinduló cikk útpályaszerkezete (Dondi és mtsai, 2007) 2D-ben: 0,23 m aszfalt (kötött '
      + 'szemcsék, Burgers-féle kontaktusok: kúszik), 0,30 m szemcsés alapréteg és földmű, ikerabronccsal '
      + 'terhelve: két 0,8 MPa-os, 0,218 m széles sáv, egymástól 0,10 m-re (a terhelés a felszíni szemcsékre hat). '
      + 'Figyeljük, ahogy az erőláncok a mélységgel szétterítik a terhelést; az abroncsok alatti és a köztük lévő '
      + 'mérőkörök a függőleges feszültséget mérik, amelyet a grafikon a mélység függvényében mutat, a homogén '
      + 'rugalmas félsíkra ható sávterhelések rugalmas megoldása mellett (egy út eltér tőle: egy keréknyom csak '
      + 'kilenc szemcse széles; több út átlaga követi).',
  },
  'pavement-cycles.json': {
    name: 'útpálya ismételt áthaladások alatt',
    description: 'Az előző jelenet útja (kötött aszfalt szemcsés alaprétegen) ikerabroncsának 4 áthaladása alatt: minden '
      + 'áthaladás 7 ms-ig a felszíni szemcsékre teszi az abroncsok 0,8 MPa-os nyomását (kb. 110 km/h-val haladó kerék), '
      + 'majd 10 ms-ra leveszi. A grafikon megmutatja, hol állnak a terhelt szemcsék minden áthaladás és minden pihenő '
      + 'végén: amit az út a kerék elhaladása után megtart, az a maradó alakváltozás, a keréknyomvályú kezdete.',
  },
  'sandbox.json': {
    name: 'homokozó',
    description: 'Üres doboz a játékhoz: válasszuk az „Egér: korongot helyez” beállítást, és kattintással ejtsünk '
      + 'le egy korongot, vagy a „falat rajzol” beállítást, és húzással rajzoljunk falat (rámpát, tölcsért, '
      + 'polcot), majd nyomjuk meg az Indítás gombot. A többi korongra helyezett korongot a program az indulás '
      + 'előtt szabad helyre tolja. Az Újra gomb visszaviszi a jelenetet az üres dobozhoz.',
  },
};

export const MATERIALS_HU: Record<string, string> = {
  sand: 'homok',
  round: 'kerek szemcse',
  clumped: 'összetett szemcse',
  rolling: 'gördülési ellenállással',
  grain: 'szemcse',
  steel: 'acél',
  glass: 'üveg',
  lead: 'ólom',
  rock: 'kőzet',
  rubber: 'gumi',
  ice: 'jég',
  asphalt: 'aszfalt',
  base: 'alapréteg',
  subgrade: 'földmű',
  e9: 'e = 0,9',
  e7: 'e = 0,7',
  e5: 'e = 0,5',
  e3: 'e = 0,3',
};

/**
 * The presets' own labels that the page shows (a depth profile's name, its reference curve's label, a measurement
 * circle's label). A `#` stands for a number: "12 cm above the outlet" is found as "# cm above the outlet" and
 * its number written back with a decimal comma.
 */
export const LABELS_HU: Record<string, string> = {
  'under the tyres': 'a kerekek alatt',
  'between the tyres': 'a kerekek között',
  'elastic half-plane': 'rugalmas félsík',
  'middle of the sample': 'a minta közepe',
  'centre of the disc': 'a korong közepe',
  '# cm above the outlet': 'a kifolyó felett # cm',
  'under tyre A, # cm deep': 'az A kerék alatt, # cm mélyen',
  'under tyre B, # cm deep': 'a B kerék alatt, # cm mélyen',
  'between the tyres, # cm deep': 'a kerekek között, # cm mélyen',
  // the stages of repeated loading (src/lab/repeated-load.ts passName, restName)
  ...Object.fromEntries(Array.from({ length: 50 }, (_, k) => [[`pass ${k + 1}`, `${k + 1}. áthaladás`], [`rest ${k + 1}`, `${k + 1}. pihenő`]]).flat()),
};

/** A preset's label in Hungarian (LABELS_HU, numbers carried over), or the label as written. */
export function labelHu(text: string): string {
  const exact = LABELS_HU[text];
  if (exact !== undefined) return exact;
  const numbers = text.match(/\d+(?:\.\d+)?/g) ?? [];
  const pattern = LABELS_HU[text.replace(/\d+(?:\.\d+)?/g, '#')];
  if (pattern === undefined || numbers.length === 0) return text;
  let k = 0;
  return pattern.replace(/#/g, () => (numbers[k++] ?? '#').replace('.', ','));
}
