// One screenshot of the Rerun web viewer: node shoot.js VIEWER_URL OUT.png [WAIT_MS]
// (default 30 s: the viewer ingests the recording before it draws the plots)
// The viewer is served by `rerun --serve-web`; WebGL, as this machine has no GPU.
const chromium = require("@sparticuz/chromium");
const puppeteer = require("puppeteer-core");

(async () => {
  const [url, out, wait = "30000"] = process.argv.slice(2);
  const browser = await puppeteer.launch({
    args: [...chromium.args, "--use-gl=angle", "--use-angle=swiftshader"],
    executablePath: await chromium.executablePath(),
    headless: true,
    defaultViewport: { width: 1600, height: 900 },
  });
  const page = await browser.newPage();
  await page.goto(url, { waitUntil: "networkidle2", timeout: 120000 });
  await new Promise((r) => setTimeout(r, Number(wait)));
  await page.screenshot({ path: out });
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
