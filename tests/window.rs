//! The explorer in a real window under Xvfb: it opens, shows particles and plots, and exits 0 by
//! itself. Needs `xvfb-run` and ImageMagick's `import` (scripts/test.sh installs them as root);
//! without them the test fails and says so.

use std::path::Path;
use std::process::Command;

fn have(tool: &str) -> bool {
    Command::new("sh").args(["-c", &format!("command -v {tool}")]).output().is_ok_and(|o| o.status.success())
}

/// Pixels in the rectangle whose channels spread by more than 60: coloured content, not UI greys.
fn coloured(img: &image::RgbImage, x0: u32, x1: u32, y0: u32, y1: u32) -> usize {
    let mut n = 0;
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            let p = img.get_pixel(x, y).0;
            let (lo, hi) = (p.iter().min().copied().unwrap_or(0), p.iter().max().copied().unwrap_or(0));
            if hi - lo > 60 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn explorer_window_shows_particles_and_plots() {
    assert!(
        have("xvfb-run") && have("import"),
        "xvfb-run or ImageMagick's import is not installed: run the tests with scripts/test.sh as root, \
         or apt-get install xvfb xauth imagemagick"
    );
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("window");
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("explorer.png");
    let _ = std::fs::remove_file(&shot);
    let runtime = dir.join("xdg");
    std::fs::create_dir_all(&runtime).unwrap();
    let script = format!(
        "'{bin}' --exit-after 16 & app=$!; sleep 12; import -window root '{shot}'; wait $app",
        bin = env!("CARGO_BIN_EXE_ptt-sph"),
        shot = shot.display()
    );
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24", "sh", "-c", &script])
        .env("XDG_RUNTIME_DIR", &runtime)
        .output()
        .expect("xvfb-run runs");
    assert!(
        out.status.success(),
        "explorer exit: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&shot).expect("screenshot written").to_rgb8();
    // The particle view is the middle of the window, the plots its right side.
    let particles = coloured(&img, 320, 840, 80, 760);
    let plots = coloured(&img, 870, 1270, 40, 760);
    assert!(particles > 2000, "particle view nearly empty: {particles} coloured pixels");
    assert!(plots > 200, "plots nearly empty: {plots} coloured pixels");
}
