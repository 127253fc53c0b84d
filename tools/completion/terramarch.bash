# Bash completion for terramarch, terramarch-view and terramarch-bench: commands,
# options, the values of the enumerated options, and files of the kinds each option
# takes. The enumerations are read from `terramarch --help`, the one place they are
# listed for users, so that a new method or AOV needs no edit here.
# Installed as share/bash-completion/completions/terramarch (and linked for the other
# two); source it by hand with `. tools/completion/terramarch.bash`.

# The words of `terramarch --help`'s line for OPTION (e.g. "--method M   cone | maxmip"),
# split on | and commas.
_terramarch_help_values() {
  local bin=$1 option=$2
  "$bin" --help 2>/dev/null | sed -n "s/^ *$option [A-Z]* *//p" | head -1 |
    sed 's/(.*//; s/[|,]/ /g'
}

_terramarch() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]}
  local bin=${COMP_WORDS[0]}
  local commands="render accuracy bake sky convert"
  local options="-o --output --width --height --spp --method --steps --set --stats --backend
                 --half --aov --quiet --shots --shard --list --json --image --format --layout
                 --crop --resize --heights --help --version"
  COMPREPLY=()
  case $prev in
    --method) mapfile -t COMPREPLY < <(compgen -W "$(_terramarch_help_values "$bin" --method)" -- "$cur"); return ;;
    --backend) mapfile -t COMPREPLY < <(compgen -W "osmesa egl" -- "$cur"); return ;;
    --format) mapfile -t COMPREPLY < <(compgen -W "exr png" -- "$cur"); return ;;
    --layout) mapfile -t COMPREPLY < <(compgen -W "faces cross strip equirect" -- "$cur"); return ;;
    --crop | --resize | --heights) return ;;  # comma-separated numbers
    --aov) mapfile -t COMPREPLY < <(compgen -W "z n p steps id albedo samples" -- "$cur"); return ;;
    --width | --height | --spp | --steps | --shard) return ;;
    --set) return ;;  # key.path=value: free text
    -o | --output | --stats | --json | --image | --shots)
      mapfile -t COMPREPLY < <(compgen -f -- "$cur"); return ;;
  esac
  if ((COMP_CWORD == 1)) && [[ $bin == *terramarch ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$commands --help --version" -- "$cur")
    return
  fi
  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$options" -- "$cur")
    return
  fi
  # Scenes, shot lists and heightmaps.
  mapfile -t COMPREPLY < <(compgen -f -X '!*.@(json|png|tif|tiff|exr|r16|r32|raw|dem|hgt|asc|bil|dt0|dt1|dt2|grd|img|vrt)' -- "$cur"; compgen -d -- "$cur")
}

complete -o filenames -F _terramarch terramarch terramarch-view terramarch-bench
