// The GIFT export read by gift-pegjs (a GIFT parser from the npm registry,
// the one behind the GIFT editors for Moodle), not by gfxlab's own tests:
// every block parses; a topic's questions give as many questions as
// `gfxlab practice --json` asks values; each is named by its kind, seed
// and id; each number's tolerance is the grader's, max(1e-6·|x|, 1e-9),
// or 0 for a count.
//
// Usage: node scripts/gift_check.mjs EXPORT.gift QUESTIONS.json SEED
import fs from "node:fs";
import { parse } from "gift-pegjs";

const [giftPath, questionsPath, seed] = process.argv.slice(2);
const parsed = parse(fs.readFileSync(giftPath, "utf8"));
const { questions } = JSON.parse(fs.readFileSync(questionsPath, "utf8"));
const failures = [];
const fail = (what) => failures.push(what);

// The values each question asks, as the export splits them.
const expected = [];
for (const q of questions) {
  for (const [name, value] of Object.entries(q.answer)) {
    const parts = Array.isArray(value) ? value.length : 1;
    for (let i = 0; i < parts; i++) expected.push({ q, name });
  }
}
if (parsed.length !== expected.length) {
  fail(`${parsed.length} GIFT questions for the ${expected.length} values asked`);
}
const titles = new Set(parsed.map((p) => p.title));
if (titles.size !== parsed.length) fail("two GIFT questions share a title");
for (const p of parsed) {
  const q = questions.find((q) => p.title.includes(`(${q.kind}, seed ${seed}, ${q.id})`));
  if (!q) fail(`no question's kind, seed and id in the title ${p.title}`);
  if (p.type === "Numerical") {
    const { number, range } = p.choices;
    const grader = Math.max(1e-6 * Math.abs(number), 1e-9);
    const exact = range === 0 && Number.isInteger(number);
    if (!exact && Math.abs(range - grader) > 1e-12 * grader) {
      fail(`${p.title}: tolerance ${range} for ${number}, the grader's is ${grader}`);
    }
  } else if (p.type !== "MC" && p.type !== "Short") {
    fail(`${p.title}: an unexpected question type ${p.type}`);
  }
  if (!p.globalFeedback || !p.globalFeedback.text) fail(`${p.title}: no worked answer`);
}
for (const f of failures) console.log(`FAIL  ${f}`);
console.log(
  `gift check: ${parsed.length} questions of ${questions.length} read by gift-pegjs; ${failures.length} failed`,
);
process.exit(failures.length ? 1 : 0);
