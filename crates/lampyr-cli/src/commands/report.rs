//! `lampyr report DIR`: `report.html` from a study's output folder (its `report.json` and files),
//! and with `--pdf` the same page printed to `report.pdf` by headless Chromium.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use lampyr::io::atomic::{remove_stale_temporaries, temporary_path};
use lampyr_study::study::html::write_report_html;
use lampyr_study::study::names;

#[derive(clap::Args)]
pub struct Args {
    /// The output folder of a study (`lampyr run` or `lampyr room`), holding its report.json.
    pub folder: PathBuf,
    /// Also print the page to report.pdf, one section a page, with headless Chromium.
    #[arg(long)]
    pub pdf: bool,
    /// The browser that prints the PDF (default: $LAMPYR_CHROMIUM, else chromium, chromium-browser,
    /// google-chrome or google-chrome-stable on the PATH).
    #[arg(long)]
    pub browser: Option<PathBuf>,
    /// Longest the browser may take to print, seconds.
    #[arg(long, default_value_t = 120.0)]
    pub timeout: f64,
}

/// Browsers that print to PDF headless, in the order they are looked for on the PATH.
const BROWSERS: [&str; 4] = ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"];

pub fn run(args: Args) -> Result<()> {
    if !(args.timeout.is_finite() && args.timeout > 0.0) {
        bail!("--timeout must be a positive number of seconds, got {}", args.timeout);
    }
    // The report's own path names its folder.
    let given_report = args.folder.file_name().is_some_and(|n| n == names::REPORT) && args.folder.is_file();
    let folder = match args.folder.parent() {
        Some(parent) if given_report => parent.to_path_buf(),
        _ => args.folder.clone(),
    };
    let folder = if folder.as_os_str().is_empty() { PathBuf::from(".") } else { folder };
    remove_stale_temporaries(&folder)?;
    crate::interrupt::writing_into(&folder);
    let written = write_report_html(&folder)?;
    let page = written.path;
    for name in &written.missing {
        eprintln!(
            "lampyr: warning: {} lists {name}, which is not in {}: the page goes without it",
            names::REPORT,
            folder.display()
        );
    }
    crate::outln!("wrote {}", page.display());
    if args.pdf {
        let browser = find_browser(args.browser.as_deref())?;
        let Ok(timeout) = Duration::try_from_secs_f64(args.timeout) else {
            bail!("--timeout {} s is too long", args.timeout);
        };
        print_pdf(&browser, &page, timeout)?;
        crate::outln!("wrote {} (printed by {})", folder.join(names::REPORT_PDF).display(), browser.display());
    }
    Ok(())
}

/// The browser to print with: the one given, else $LAMPYR_CHROMIUM, else the first of
/// [`BROWSERS`] on the PATH; an error that says how to install one.
fn find_browser(given: Option<&Path>) -> Result<PathBuf> {
    let named = match given {
        Some(path) => Some((path.to_path_buf(), "--browser")),
        None => std::env::var_os("LAMPYR_CHROMIUM").map(|p| (PathBuf::from(p), "$LAMPYR_CHROMIUM")),
    };
    if let Some((path, by)) = named {
        if path.is_file() {
            return Ok(path);
        }
        let what = if path.is_dir() { "is a folder, not the browser's program" } else { "does not exist" };
        bail!("{by} names {}, which {what}: give the path of chromium or google-chrome", path.display());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in BROWSERS {
        for dir in std::env::split_paths(&path) {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
    }
    bail!(
        "--pdf prints with headless Chromium, and none was found ({} on the PATH, or $LAMPYR_CHROMIUM): install it \
         (Debian and Ubuntu: apt-get install chromium; Fedora: dnf install chromium; macOS and Windows: Google \
         Chrome) or give --browser PATH; report.html is written and opens in any browser",
        BROWSERS.join(", ")
    )
}

/// The `file://` URL of the absolute path `path`: every byte but the unreserved ones and '/'
/// percent-encoded (RFC 3986), so that a folder named "room #3" or "50%" is the folder.
fn file_url(path: &Path) -> String {
    let mut url = String::from("file://");
    for &b in path.as_os_str().as_encoded_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            url.push(b as char);
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url
}

/// Whether this process runs as root (Chromium's sandbox refuses root without --no-sandbox).
fn running_as_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("Uid:")).map(|l| l.split_whitespace().nth(1) == Some("0")))
        .unwrap_or(false)
}

/// Prints `page` to `report.pdf` beside it: into a temporary file, renamed when the browser has
/// finished and the file is a PDF; the browser is stopped after `timeout` (Ctrl-C stops it with
/// this command: both are in the terminal's process group).
fn print_pdf(browser: &Path, page: &Path, timeout: Duration) -> Result<PathBuf> {
    let page = page.canonicalize().with_context(|| format!("{}", page.display()))?;
    let folder = page.parent().context("the page has no folder")?.to_path_buf();
    let pdf = folder.join(names::REPORT_PDF);
    // A PDF of an earlier page goes first: a failed print must not leave it to be sent by mistake.
    if pdf.is_file() {
        std::fs::remove_file(&pdf).with_context(|| format!("{}", pdf.display()))?;
    }
    // Temporary names that a later run removes should this one be killed.
    let partial = temporary_path(&pdf)?;
    let log = temporary_path(&folder.join("chromium.log"))?;
    let profile = std::env::temp_dir().join(format!("lampyr-chromium-{}", std::process::id()));
    let cleanup = || {
        let _ = std::fs::remove_file(&partial);
        let _ = std::fs::remove_dir_all(&profile);
        let _ = std::fs::remove_file(&log);
    };
    // The browser's messages go to a file: a pipe that nobody reads while it prints could fill.
    let log_file = std::fs::File::create(&log).with_context(|| format!("{}", log.display()))?;
    let mut command = Command::new(browser);
    command
        .arg("--headless=new")
        .arg("--no-pdf-header-footer")
        .arg("--disable-extensions")
        .arg("--no-first-run")
        // The page asks for nothing; these keep the browser itself off the network too.
        .arg("--proxy-server=127.0.0.1:9")
        .arg("--disable-background-networking")
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", partial.display()))
        .arg(file_url(&page))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::from(log_file));
    if running_as_root() {
        command.arg("--no-sandbox");
    }
    let mut child = command.spawn().with_context(|| format!("could not start {}", browser.display()))?;
    let started = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) => {}
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                cleanup();
                bail!("waiting for {}: {e}", browser.display());
            }
        }
        if started.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            cleanup();
            bail!(
                "{} took more than {:.0} s to print the page: report.pdf not written",
                browser.display(),
                timeout.as_secs_f64()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = std::fs::read_to_string(&log).ok();
    let printed = std::fs::read(&partial).ok().filter(|b| b.starts_with(b"%PDF"));
    if !status.success() || printed.is_none() {
        cleanup();
        let tail: String = stderr.unwrap_or_default().lines().rev().take(5).collect::<Vec<_>>().join(" | ");
        bail!("{} did not print the page ({status}): {tail}", browser.display());
    }
    std::fs::rename(&partial, &pdf).with_context(|| format!("{}", pdf.display()))?;
    cleanup();
    Ok(pdf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_urls_encode_what_a_url_reads_otherwise() {
        assert_eq!(file_url(Path::new("/tmp/room #3/50%/report.html")), "file:///tmp/room%20%233/50%25/report.html");
        assert_eq!(file_url(Path::new("/a/é.html")), "file:///a/%C3%A9.html");
    }
}
